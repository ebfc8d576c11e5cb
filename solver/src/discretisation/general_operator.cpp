#include "discretisation/general_operator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include <omp.h>

#include "common/parallel.hpp"
#include "discretisation/neighbours.hpp"
#include "linear/multigrid.hpp"
#include "linear/shifted_product.hpp"
#include "poresph/kernel.hpp"
#include "poresph/pair_aperture.hpp"

namespace poresph::detail {

namespace {
/// V_j K_ij F(r_ij): the weight of neighbour j (at d = x_j - x_i) in particle i's row of A. A set
/// with sub-voxel pair apertures c_ij (pair_aperture.hpp) has the pair conductance
/// c_ij dx^(2 dim) K_ij F in place of V_i V_j K_ij F.
inline double pairWeight(const ParticleSet& p, const CubicSpline& kernel, double Di, double D_e, std::size_t i,
                         std::size_t j, const Vec3& d, double dist) {
  const double w = p.volume[j] * pairDiffusivity(Di, D_e * p.diffusivity[j]) * kernel.F(dist);
  if (p.aperture.empty()) return w;
  std::array<int, 3> o{0, 0, 0};
  double cell = 1.0;  // dx^dim, without pow: this runs for every pair, several times
  for (int a = 0; a < p.dim; ++a) {
    o[std::size_t(a)] = int(std::lround(d[std::size_t(a)] / p.dx));
    cell *= p.dx;
  }
  return w * pairAperture(p, i, j, o) * cell * cell / (p.volume[i] * p.volume[j]);
}
}  // namespace

SphSystem buildSphSystem(const ParticleSet& p, const std::vector<bool>& dynamic, const std::vector<double>& held,
                         double D_e, double h, int threads) {
  return buildSphSystem(p, CellList(p.position, p.dim, 2.0 * h), dynamic, held, D_e, h, threads);
}

SphSystem buildSphSystem(const ParticleSet& p, const CellList& cells, const std::vector<bool>& dynamic,
                         const std::vector<double>& held, double D_e, double h, int threads) {
  const int nt = resolveThreads(threads);
  const CubicSpline kernel(p.dim, h);
  SphSystem s;
  s.unknown.assign(p.size(), -1);
  for (std::size_t i : cells.order())
    if (dynamic[i]) {
      s.unknown[i] = long(s.particle.size());
      s.particle.push_back(i);
    }
  const long n = long(s.particle.size());

  // Pass 1: entries per row (diagonal + dynamic neighbours); pass 2 fills the rows in place.
  std::vector<int> outer(std::size_t(n) + 1, 0);
  std::vector<std::size_t> pairs(std::size_t(n), 0);
#pragma omp parallel for num_threads(nt) schedule(dynamic, 256)
  for (long r = 0; r < n; ++r) {
    int count = 1;
    std::size_t all = 0;
    cells.forEachNeighbour(s.particle[std::size_t(r)], [&](std::size_t j, const Vec3&, double) {
      ++all;
      if (dynamic[j]) ++count;
    });
    outer[std::size_t(r) + 1] = count;
    pairs[std::size_t(r)] = all;
  }
  for (long r = 0; r < n; ++r) outer[std::size_t(r) + 1] += outer[std::size_t(r)];
  for (std::size_t c : pairs) s.interactions += c;

  s.A.resize(n, n);
  s.A.resizeNonZeros(outer.back());
  std::copy(outer.begin(), outer.end(), s.A.outerIndexPtr());
  int* inner = s.A.innerIndexPtr();
  double* value = s.A.valuePtr();
  s.b.setZero(n);
#pragma omp parallel num_threads(nt)
  {
    std::vector<std::pair<int, double>> row;
#pragma omp for schedule(dynamic, 256)
    for (long r = 0; r < n; ++r) {
      const std::size_t i = s.particle[std::size_t(r)];
      const double Di = D_e * p.diffusivity[i];
      double diag = 0.0, rhs = 0.0;
      row.clear();
      cells.forEachNeighbour(i, [&](std::size_t j, const Vec3& d, double dist) {
        const double w = pairWeight(p, kernel, Di, D_e, i, j, d, dist);
        diag -= w;
        if (dynamic[j])
          row.emplace_back(int(s.unknown[j]), w);
        else
          rhs += w * held[j];
      });
      row.emplace_back(int(r), diag);
      std::sort(row.begin(), row.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      int k = outer[std::size_t(r)];
      for (const auto& [col, w] : row) {
        inner[k] = col;
        value[k++] = w;
      }
      s.b[r] = rhs;
    }
  }
  return s;
}

GeneralOperator::GeneralOperator(const ParticleSet& p, const std::vector<bool>& dynamic, double D_e, double h,
                                 int threads, const Wrap& wrap)
    : particles_(&p),
      dynamic_(&dynamic),
      D_e_(D_e),
      h_(h),
      threads_(threadsFor(p.size(), threads)),
      cells_(p.position, p.dim, 2.0 * h, wrap) {
  std::vector<double> held(p.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) held[i] = p.kind[i] == Kind::Inlet ? 1.0 : 0.0;
  sys_ = buildSphSystem(p, cells_, dynamic, held, D_e, h, threads);
  const long n = sys_.A.rows();
  v_.resize(n);
  for (long r = 0; r < n; ++r) v_[r] = p.volume[sys_.particle[std::size_t(r)]];
  // Heun's explicit step is refused on sub-voxel cut cells (transient.cpp), so nothing reads A
  // there: K takes its storage instead of a copy.
  if (p.aperture.empty()) K_ = sys_.A;
  else K_.swap(sys_.A);  // Eigen 3.4 copies on a move assignment
  for (long r = 0; r < n; ++r)
    for (RowMatrix::InnerIterator it(K_, r); it; ++it) it.valueRef() *= -v_[r];
  kdiag_ = K_.diagonal();
  f_ = v_.cwiseProduct(sys_.b);
}

void GeneralOperator::apply(const Member& m, const Eigen::VectorXd& x, Eigen::VectorXd& y, double a, double s,
                            double gamma, double delta, const Eigen::VectorXd* base) const {
  shiftedProduct(m, K_, v_, x, y, a, s, gamma, delta, base, 16);  // a row costs about 16 products
}

template <class Term>
Eigen::VectorXd GeneralOperator::neighbourSums(Term&& term) const {
  const ParticleSet& p = *particles_;
  const CubicSpline kernel(p.dim, h_);
  Eigen::VectorXd out(static_cast<long>(size()));
  forRange(0, size(), threads_, [&](std::size_t r0, std::size_t r1) {
    for (std::size_t r = r0; r < r1; ++r) {
      const std::size_t i = sys_.particle[r];
      const double Di = D_e_ * p.diffusivity[i];
      double sum = 0.0;
      cells_.forEachNeighbour(i, [&](std::size_t j, const Vec3& d, double dist) {
        sum += term(j, d, pairWeight(p, kernel, Di, D_e_, i, j, d, dist));
      });
      out[long(r)] = sum;
    }
  });
  return out;
}

template <class Weight>
std::array<double, 3> GeneralOperator::pairMoments(Weight&& weight) const {
  const ParticleSet& p = *particles_;
  const CubicSpline kernel(p.dim, h_);
  std::array<double, 3> sum{0, 0, 0};
  for (std::size_t r = 0; r < size(); ++r) {
    const std::size_t i = sys_.particle[r];
    const double Di = D_e_ * p.diffusivity[i];
    cells_.forEachNeighbour(i, [&](std::size_t j, const Vec3& d, double dist) {
      const double u = weight(r, j, d, p.volume[i] * pairWeight(p, kernel, Di, D_e_, i, j, d, dist));
      for (int b = 0; b < 3; ++b) sum[std::size_t(b)] += u * d[std::size_t(b)];
    });
  }
  return sum;
}

Eigen::VectorXd GeneralOperator::heldSource(const std::vector<double>& held) const {
  return neighbourSums([&](std::size_t j, const Vec3&, double w) { return (*dynamic_)[j] ? 0.0 : w * held[j]; });
}

double GeneralOperator::outletFlow(const Eigen::VectorXd& x) const {
  // sum_o V_o sum_j V_j K_oj F(r_oj) (C_j - C_o), C_o = 0, inlet particles at 1.
  const ParticleSet& p = *particles_;
  std::vector<double> c(p.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) c[i] = p.kind[i] == Kind::Inlet ? 1.0 : 0.0;
  gather(x, c);
  const CubicSpline kernel(p.dim, h_);
  double flow = 0.0;
  for (std::size_t o = 0; o < p.size(); ++o) {
    if (p.kind[o] != Kind::Outlet) continue;
    const double Do = D_e_ * p.diffusivity[o];
    cells_.forEachNeighbour(o, [&](std::size_t j, const Vec3& d, double dist) {
      flow += p.volume[o] * pairWeight(p, kernel, Do, D_e_, o, j, d, dist) * (c[j] - c[o]);
    });
  }
  return flow;
}

std::array<double, 3> GeneralOperator::pairFlux(const Eigen::VectorXd& x) const {
  const ParticleSet& p = *particles_;
  return pairMoments([&](std::size_t r, std::size_t j, const Vec3&, double vw) {
    const bool unknown = (*dynamic_)[j];
    const double cj = unknown ? x[sys_.unknown[j]] : p.kind[j] == Kind::Inlet ? 1.0 : 0.0;
    // A pair of unknowns is met from both ends, a pair with a held particle once.
    return (unknown ? 0.5 : 1.0) * vw * (cj - x[long(r)]);
  });
}

Eigen::VectorXd GeneralOperator::cellSource(int axis) const {
  Eigen::VectorXd f = neighbourSums(
      [&](std::size_t j, const Vec3& d, double w) { return (*dynamic_)[j] ? w * d[std::size_t(axis)] : 0.0; });
  return f.cwiseProduct(v_);
}

std::array<double, 3> GeneralOperator::cellFlux(const Eigen::VectorXd& chi, int axis) const {
  return pairMoments([&](std::size_t r, std::size_t j, const Vec3& d, double vw) {
    if (!(*dynamic_)[j]) return 0.0;
    return 0.5 * vw * (d[std::size_t(axis)] + chi[sys_.unknown[j]] - chi[long(r)]);
  });
}

Eigen::VectorXd GeneralOperator::scatter(const std::vector<double>& c) const {
  Eigen::VectorXd x(static_cast<long>(size()));
  for (std::size_t r = 0; r < sys_.particle.size(); ++r) x[long(r)] = c[sys_.particle[r]];
  return x;
}

void GeneralOperator::gather(const Eigen::VectorXd& x, std::vector<double>& c) const {
  for (std::size_t r = 0; r < sys_.particle.size(); ++r) c[sys_.particle[r]] = x[long(r)];
}

std::unique_ptr<Preconditioner> GeneralOperator::preconditioner() const {
  return multigridPreconditioner(*this);
}

}  // namespace poresph::detail
