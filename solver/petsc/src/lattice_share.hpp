#pragma once
// One rank's share of a lattice medium file in a distributed solve (solveSteadyByBox,
// solveTensorByBox): its box of the DMDA split (box_split.hpp) read with a one-site halo; its
// fluid sites numbered as matrix rows, after those of the ranks before it; the neighbours' row
// numbers and values by a DMDA ghost exchange (periodic along the wrapped axes); the rows of the
// lattice path's K (METHOD.md's 26-neighbour stencil, lattice_detect.hpp's weights) and the pair
// moments of a solution. No rank holds more than its box and halo. Collective where marked.
//
//   LatticeLayout layout = acceptedLayout(path, [&](const LatticeLayout& l) { return refusal(l, s); });
//   LatticeShare sh(layout, {wrap, mirror, held_axis}, h, D_e);
//   sh.read(wrap, stats);                                   // collective; sh.inputs, sh.fluid_total
//   sh.numberRows();                                        // collective
//   sh.assemble(shift, [&](PetscInt row, const LatticeOffset& o, Reach kind) { source[row] += o.w; });
//   KspSolve ksp(sh.A, stats);  ...  ksp.solve(sh.b, sh.x, ...);
//   std::array<double, 3> m = sh.pairMoments([&](const PairEnd& e) { return 0.5 * (e.xj - e.xs); });
#include <petscdmda.h>

#include <array>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "box_split.hpp"
#include "collective.hpp"
#include "poresph/lattice_box.hpp"
#include "poresph/petsc_rank_input.hpp"
#include "poresph/petsc_solver.hpp"
#include "split_csr.hpp"

namespace poresph::petsc::detail {

/// How the lattice ends: per axis wrapped (periodic) or mirrored, else a wall; along held_axis
/// (the gradient axis of a steady solve; -1 for none) the held inlet and outlet layers lie beyond
/// the ends.
struct LatticeEnds {
  std::array<bool, 3> wrap{false, false, false}, mirror{false, false, false};
  int held_axis = -1;
};

/// A lattice offset of the stencil and its pair weight (K's off-diagonal is -w).
struct LatticeOffset {
  std::array<int, 3> d;
  double w;
};

/// What an offset of a site reaches: a held layer or a fluid site (walls and solid sites reach nothing).
enum class Reach { Inlet, Outlet, Site };

/// One reached neighbour of an owned site, for pairMoments' weight: the site's value xs, the
/// neighbour's xj (0 for a held layer), what it is and the offset.
struct PairEnd {
  double xs, xj;
  Reach kind;
  const LatticeOffset& offset;
};

/// Collective: the metadata of `path` (MediumError alike on every rank), or std::invalid_argument
/// "<why>: read the medium whole" when refusal(layout) gives a reason (every rank alike).
template <class Refusal>
LatticeLayout acceptedLayout(const std::string& path, Refusal&& refusal);

/// The CG iteration cap: `given`, or the lattice path's default when 0.
inline PetscInt latticeMaxIterations(int given) { return PetscInt(given > 0 ? given : 1000); }

class LatticeShare {
 public:
  /// h <= dx (the 3^d stencil): the caller refuses larger h.
  LatticeShare(const LatticeLayout& layout, const LatticeEnds& ends, double h, double D_e);
  ~LatticeShare();
  LatticeShare(const LatticeShare&) = delete;
  LatticeShare& operator=(const LatticeShare&) = delete;

  /// Collective: reads this rank's box with a halo of one site (wrapped across the faces of the
  /// `halo_wrap` axes, else clipped), checks the boxes' counts against the file's, gathers every
  /// rank's RankInput into `inputs` and sums the fluid sites into `fluid_total`; stats' ranks,
  /// grid, split and unknowns. MediumError for the file, std::invalid_argument for a box PETSc
  /// cannot split, alike on every rank.
  void read(const std::array<bool, 3>& halo_wrap, PetscSolveStats& stats);
  /// Collective: this rank's rows, and every neighbour's row number in the ghosts.
  void numberRows();
  /// Collective: A = shift I + K over this rank's rows; visit(row, offset, kind), the row
  /// counted from this rank's first, for every held layer or fluid site an owned site reaches.
  /// Creates b and x (x = 0). MediumError, alike on every rank, when a neighbour's owner saw a
  /// site this rank read otherwise.
  void assemble(double shift, const std::function<void(PetscInt, const LatticeOffset&, Reach)>& visit);
  /// Collective: sum over owned sites s and reached neighbours j of w d_b dx weight(s, j), for
  /// b = 0, 1, 2, summed over the ranks, with x the solution (this rank's rows).
  std::array<double, 3> pairMoments(const std::function<double(const PairEnd&)>& weight);

  const LatticeLayout& layout;
  LatticeEnds ends;
  std::vector<LatticeOffset> stencil;  ///< the offsets of nonzero weight
  std::vector<RankInput> inputs;       ///< every rank's, on every rank
  long long fluid_total = 0;           ///< over every rank: the matrix's rows
  PetscInt owned = 0;                  ///< this rank's rows
  Mat A = nullptr;
  Vec b = nullptr, x = nullptr;

 private:
  std::size_t boxIndex(int i, int j, int k) const;
  std::size_t ghostIndex(const std::array<int, 3>& c) const;
  /// c, a site plus an offset, mapped to what it reaches (a mirrored face's image: the site
  /// beside the face; a wrapped face's: the DMDA's periodic ghost beyond the face); false beyond a wall.
  bool reach(std::array<int, 3>& c, Reach& kind) const;
  void createDmda();
  void exchange(const std::function<double(std::size_t)>& value);
  void releaseVectors();
  template <class Fn>
  void forEachOwnedSite(Fn&& fn) const;

  int dim = 3;
  std::array<int, 3> n{1, 1, 1};
  double dx = 0.0;
  BoxSplit split;
  SiteBox box;
  LatticeBoxSites sites;
  DM da = nullptr;
  Vec global = nullptr, local = nullptr;
  PetscInt gs[3] = {0, 0, 0}, gm[3] = {1, 1, 1};  // ghost corners and widths
  std::vector<PetscInt> row;                      // per box site (x fastest): its matrix row, or -1
  PetscInt first = 0;
  SplitCsr csr;                                   // A's storage
};

template <class Refusal>
LatticeLayout acceptedLayout(const std::string& path, Refusal&& refusal) {
  LatticeLayout l = collectively([&] { return readLatticeLayout(path); });
  if (const std::string why = refusal(l); !why.empty()) throw std::invalid_argument(why + ": read the medium whole");
  return l;
}

}  // namespace poresph::petsc::detail
