// Discretisation: validation, lattice detection and connectivity once; the operator on first use.
#include "poresph/discretisation.hpp"

#include <chrono>
#include <stdexcept>
#include <string>

#include "common/parallel.hpp"
#include "common/validate.hpp"
#include "discretisation/general_operator.hpp"
#include "discretisation/lattice_connectivity.hpp"
#include "discretisation/lattice_detect.hpp"
#include "discretisation/lattice_operator.hpp"

namespace poresph {

Discretisation::Discretisation(const ParticleSet& p, const DiscretisationSettings& s) : particles_(&p), settings_(s) {
  const auto start = std::chrono::steady_clock::now();
  detail::validateParticles(p);
  detail::requirePositive(s.D_e, "D_e");
  detail::requirePositive(s.h_factor, "h_factor");
  if (s.h_factor > 8.0)  // the solvers accept up to 4 (requireMeaningful); the flood fill up to 8
    throw std::invalid_argument("h_factor = " + detail::num(s.h_factor) + " must be at most 8");
  detail::requireWrappable(p, s.wrap, s.mirror);
  if (!p.aperture.empty()) {  // sub-voxel apertures: the h = dx stencil, across the geometry's periodic faces
    if (h() > p.dx * (1.0 + 1e-12))
      throw std::invalid_argument("h_factor = " + detail::num(s.h_factor) +
                                  ": a medium with sub-voxel pair apertures needs h <= dx (its apertures cover the 3^dim stencil)");
    for (int a = 0; a < p.dim; ++a) {
      const std::string axis(1, "xyz"[a]);
      if (s.mirror[std::size_t(a)])
        throw std::invalid_argument("a medium with sub-voxel pair apertures cannot be mirrored (axis " + axis +
                                    "): its apertures are not computed across a mirror");
      if (s.wrap[std::size_t(a)] && !p.periodic[std::size_t(a)])
        throw std::invalid_argument("a medium with sub-voxel pair apertures is wrapped only along the axes its geometry is "
                                    "periodic along (not " + axis + "; mkmedium --periodic)");
    }
  }
  threads_ = detail::threadsFor(p.size(), detail::resolveThreads(s.threads));
  if (!s.general_path && p.aperture.empty())  // the lattice operator has one weight per neighbour class
    if (auto grid = detail::detectLattice(p, h(), s.D_e, s.wrap, s.mirror, threads_))
      lattice_ = std::make_unique<detail::LatticeGrid>(std::move(*grid));
  if (!lattice_)  // the cell list's minimum image sees one image of each neighbour
    for (int a = 0; a < p.dim; ++a)
      if (s.wrap[std::size_t(a)] && p.hi[a] - p.lo[a] < 4.0 * h())
        throw std::invalid_argument(std::string("the period along the wrapped axis ") + "xyz"[a] + " (" +
                                    detail::num(p.hi[a] - p.lo[a]) + " m) is shorter than twice the kernel's reach 2h");
  connectivity_ = lattice_ ? detail::latticeConnectivity(p, *lattice_, threads_) : detail::unionFindConnectivity(p, h(), detail::wrapOf(p, s.wrap, s.mirror));
  unknowns_.assign(p.size(), false);
  for (std::size_t i = 0; i < p.size(); ++i)
    unknowns_[i] = s.exclude_closed ? bool(connectivity_.open[i]) : p.kind[i] == Kind::Fluid;
  build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Discretisation::~Discretisation() = default;

const detail::Operator& Discretisation::op() const {
  if (!op_) {
    if (lattice_)
      op_ = std::make_unique<detail::LatticeOperator>(*particles_, *lattice_, unknowns_, threads_);
    else
      op_ = std::make_unique<detail::GeneralOperator>(*particles_, unknowns_, settings_.D_e, h(), threads_,
                                                      detail::wrapOf(*particles_, settings_.wrap, settings_.mirror));
  }
  return *op_;
}

}  // namespace poresph
