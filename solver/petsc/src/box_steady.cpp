// solveSteadyByBox (petsc_box_steady.hpp): per rank, read the box, number its fluid sites, learn
// the neighbours' numbers by a DMDA ghost exchange, build the rows, solve, reduce the fluxes.
#include "poresph/petsc_box_steady.hpp"

#include <petscdmda.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "box_split.hpp"
#include "discretisation/lattice_detect.hpp"
#include "ksp_solve.hpp"
#include "petsc_error.hpp"
#include "poresph/stencil.hpp"
#include "poresph/steady_tau.hpp"
#include "split_csr.hpp"

namespace poresph::petsc {

using detail::check;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Runs fn on every rank; if it throws on any, every rank throws the same: the message and kind of
// the lowest rank that failed (so no rank waits in a collective call the others left).
template <class Fn>
auto collectively(Fn&& fn) -> decltype(fn()) {
  enum Kind : int { kNone = 0, kMedium, kArgument, kOther };
  int kind = kNone;
  std::string what;
  std::optional<decltype(fn())> value;
  try {
    value.emplace(fn());
  } catch (const MediumError& e) {
    kind = kMedium, what = e.what();
  } catch (const std::invalid_argument& e) {
    kind = kArgument, what = e.what();
  } catch (const std::exception& e) {
    kind = kOther, what = e.what();
  }
  int rank = 0, ranks = 1;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &ranks);
  const int mine = kind == kNone ? ranks : rank;
  int first = ranks;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, PETSC_COMM_WORLD);
  if (first == ranks) return std::move(*value);
  int head[2] = {kind, int(what.size())};
  MPI_Bcast(head, 2, MPI_INT, first, PETSC_COMM_WORLD);
  what.resize(std::size_t(head[1]));
  MPI_Bcast(what.data(), head[1], MPI_CHAR, first, PETSC_COMM_WORLD);
  if (head[0] == kMedium) throw MediumError(what);
  if (head[0] == kArgument) throw std::invalid_argument(what);
  throw std::runtime_error(what);
}

std::string axisName(int a) { return std::string(1, "xyz"[a]); }

}  // namespace

std::string boxSteadyRefusal(const LatticeLayout& l, const SteadySettings& s) {
  const ParticleSet& p = l.frame;
  if (s.h_factor > 1.0 + 1e-12)
    return "the distributed steady solve takes h <= dx (h_factor " + std::to_string(s.h_factor) + ")";
  if (!l.info.flood_filled)
    return l.path + ": not flood-filled (closed pores may remain, which only a flood fill of the whole medium finds)";
  for (int a = 0; a < 3; ++a) {
    const std::size_t u = std::size_t(a);
    if ((s.wrap[u] || s.mirror[u]) && (a == p.axis || a >= p.dim))
      return "the distributed steady solve wraps or mirrors lateral axes only, not " + axisName(a);
    if (s.wrap[u] && s.mirror[u]) return "axis " + axisName(a) + " cannot be both wrapped and mirrored";
    if (a != p.axis && a < p.dim && p.periodic[u] && !s.wrap[u])
      return l.path + " is periodic along " + axisName(a) +
             " and its flood fill wrapped there: walls or mirror planes there may close pores, which only a flood "
             "fill of the whole medium finds";
  }
  // The fill's connectivity: sites joined when r < 2 h_fill. A smaller h here could split a pore.
  const nlohmann::json params = nlohmann::json::parse(l.info.generator_params, nullptr, false);
  if (params.is_object() && params.contains("h_factor") && params["h_factor"].is_number() &&
      params["h_factor"].get<double>() > s.h_factor * (1.0 + 1e-12))
    return l.path + " was flood-filled at h_factor " + std::to_string(params["h_factor"].get<double>()) +
           ", above this solve's " + std::to_string(s.h_factor) + ": pores joined there may be split here";
  return "";
}

namespace {

// One rank's share of the lattice: its box, the fluid sites read, and a DMDA (the split's own
// ownership ranges, one ghost site, periodic where the solve wraps) whose ghosted local vectors
// carry the neighbours' values.
struct Share {
  const LatticeLayout& layout;
  const SteadySettings& settings;
  int dim = 3, axis = 2;
  std::array<int, 3> n{1, 1, 1};
  SiteBox box;
  LatticeBoxSites sites;
  DM da = nullptr;
  Vec global = nullptr, local = nullptr;
  PetscInt gs[3] = {0, 0, 0}, gm[3] = {1, 1, 1};  // ghost corners and widths
  std::vector<PetscInt> row;                      // per box site (x fastest): its matrix row, or -1
  PetscInt first = 0, owned = 0, total = 0;

  Share(const LatticeLayout& l, const SteadySettings& s) : layout(l), settings(s) {}
  ~Share() {
    releaseVectors();
    DMDestroy(&da);
  }

  void createDmda(const detail::BoxSplit& split) {
    auto boundary = [&](int a) { return settings.wrap[std::size_t(a)] ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_NONE; };
    const std::array<std::vector<PetscInt>, 3>& w = split.widths;
    if (dim == 3)
      check(DMDACreate3d(PETSC_COMM_WORLD, boundary(0), boundary(1), boundary(2), DMDA_STENCIL_BOX, n[0], n[1], n[2],
                         split.ranks_per_axis[0], split.ranks_per_axis[1], split.ranks_per_axis[2], 1, 1, w[0].data(),
                         w[1].data(), w[2].data(), &da),
            "DMDACreate3d");
    else
      check(DMDACreate2d(PETSC_COMM_WORLD, boundary(0), boundary(1), DMDA_STENCIL_BOX, n[0], n[1],
                         split.ranks_per_axis[0], split.ranks_per_axis[1], 1, 1, w[0].data(), w[1].data(), &da),
            "DMDACreate2d");
    check(DMSetUp(da), "DMSetUp");
    check(DMDAGetGhostCorners(da, &gs[0], &gs[1], &gs[2], &gm[0], &gm[1], &gm[2]), "DMDAGetGhostCorners");
  }
  // The vectors over every box site are made for an exchange and let go during the solve,
  // where PETSc's and hypre's memory peaks.
  void releaseVectors() {
    VecDestroy(&local);
    VecDestroy(&global);
  }

  // The owned values (per box site, x fastest) into the ghosted local vector.
  void exchange(const std::function<double(std::size_t)>& value) {
    if (!global) check(DMCreateGlobalVector(da, &global), "DMCreateGlobalVector");
    if (!local) check(DMCreateLocalVector(da, &local), "DMCreateLocalVector");
    PetscScalar* g = nullptr;
    check(VecGetArray(global, &g), "VecGetArray");
    for (std::size_t q = 0; q < box.sites(); ++q) g[q] = value(q);
    check(VecRestoreArray(global, &g), "VecRestoreArray");
    check(DMGlobalToLocalBegin(da, global, INSERT_VALUES, local), "DMGlobalToLocal");
    check(DMGlobalToLocalEnd(da, global, INSERT_VALUES, local), "DMGlobalToLocal");
  }
  std::size_t boxIndex(int i, int j, int k) const {
    const std::size_t nx = std::size_t(box.hi[0] - box.lo[0]), ny = std::size_t(box.hi[1] - box.lo[1]);
    return std::size_t(i - box.lo[0]) + nx * (std::size_t(j - box.lo[1]) + ny * std::size_t(k - box.lo[2]));
  }
  std::size_t ghostIndex(const std::array<int, 3>& c) const {
    return std::size_t(c[0] - gs[0]) + std::size_t(gm[0]) * (std::size_t(c[1] - gs[1]) + std::size_t(gm[1]) * std::size_t(c[2] - gs[2]));
  }

  enum class Neighbour { None, Inlet, Outlet, Site };
  // What the lattice offset d of site c reaches: nothing (beyond a wall), a held layer, or a
  // lattice site (c mapped to it: a mirrored face's image is the site beside the face; a
  // wrapped face's is in the DMDA's periodic ghosts, at the coordinate beyond the face).
  Neighbour reach(std::array<int, 3>& c) const {
    for (int a = 0; a < dim; ++a) {
      const std::size_t u = std::size_t(a);
      if (a == axis || c[u] >= 0 && c[u] < n[u]) continue;
      if (settings.mirror[u]) c[u] = c[u] < 0 ? 0 : n[u] - 1;
      else if (!settings.wrap[u]) return Neighbour::None;
    }
    const int along = c[std::size_t(axis)];
    return along < 0 ? Neighbour::Inlet : along >= n[std::size_t(axis)] ? Neighbour::Outlet : Neighbour::Site;
  }
};

struct Offset {
  std::array<int, 3> d;
  double w;
};

}  // namespace

BoxSteadyResult solveSteadyByBox(const std::string& path, const SteadySettings& s) {
  const auto start = Clock::now();
  validateSteadySettings(s);
  BoxSteadyResult out;
  out.layout = collectively([&] { return readLatticeLayout(path); });
  const LatticeLayout& l = out.layout;
  const ParticleSet& p = l.frame;
  if (const std::string why = boxSteadyRefusal(l, s); !why.empty()) throw std::invalid_argument(why + ": read the medium whole");

  Share sh(l, s);
  sh.dim = p.dim;
  sh.axis = p.axis;
  sh.n = l.dims;
  int rank = 0, ranks = 1;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &ranks);
  const detail::BoxSplit split = detail::splitBox({sh.n[0], sh.n[1], sh.n[2]}, p.dim);
  const auto [lo, hi] = split.box(rank);
  for (std::size_t a = 0; a < 3; ++a) sh.box.lo[a] = int(lo[a]), sh.box.hi[a] = int(hi[a]);
  sh.sites = collectively([&] { return readLatticeBox(l, sh.box, 1); });
  out.stats.ranks = ranks;
  out.stats.grid = {sh.n[0], sh.n[1], sh.n[2]};
  out.stats.split = split.ranks_per_axis;

  // The boxes partition the lattice, so together they hold the file's counts.
  long long counts[2] = {(long long)sh.sites.box_fluid_sites, (long long)sh.sites.box_solid_sites}, sums[2] = {0, 0};
  MPI_Allreduce(counts, sums, 2, MPI_LONG_LONG, MPI_SUM, PETSC_COMM_WORLD);
  checkPartitionCounts(l, sums[0], sums[1]);
  {
    long long mine[9] = {sh.box.lo[0], sh.box.lo[1], sh.box.lo[2], sh.box.hi[0], sh.box.hi[1], sh.box.hi[2],
                         counts[0], (long long)sh.sites.voxels_read, (long long)sh.sites.read.sites()};
    std::vector<long long> all(std::size_t(9 * ranks));
    MPI_Allgather(mine, 9, MPI_LONG_LONG, all.data(), 9, MPI_LONG_LONG, PETSC_COMM_WORLD);
    for (int r = 0; r < ranks; ++r) {
      const long long* v = &all[std::size_t(9 * r)];
      out.ranks.push_back({{int(v[0]), int(v[1]), int(v[2])}, {int(v[3]), int(v[4]), int(v[5])}, v[6], v[7], v[8]});
    }
  }
  const double read_seconds = since(start);

  SteadyResult& r = out.steady;
  r.lattice_path = true;
  r.connectivity_seconds = read_seconds;
  const double volume = std::pow(p.dx, p.dim);
  r.porosity_open = double(l.fluid_site_count) * volume / p.columnVolume();
  r.flux_open = openColumnFluxLinear(p, s.D_e, s.h_factor * p.dx, s.wrap, s.mirror);
  out.stats.unknowns = sums[0];
  if (sums[0] == 0) {  // no fluid: nothing to solve, nothing connected
    r.tau = steadyTau(r.porosity_open, r.flux_open, 0.0);
    r.wall_seconds = since(start);
    return out;
  }

  // Rows: this rank's fluid sites in its box's x-fastest order, after those of the ranks before it.
  const auto t_assembly = Clock::now();
  sh.row.assign(sh.box.sites(), -1);
  for (int k = sh.box.lo[2]; k < sh.box.hi[2]; ++k)
    for (int j = sh.box.lo[1]; j < sh.box.hi[1]; ++j)
      for (int i = sh.box.lo[0]; i < sh.box.hi[0]; ++i)
        if (sh.sites.fluid(i, j, k)) sh.row[sh.boxIndex(i, j, k)] = sh.owned++;
  MPI_Exscan(&sh.owned, &sh.first, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD);
  if (rank == 0) sh.first = 0;
  for (PetscInt& q : sh.row)
    if (q >= 0) q += sh.first;
  sh.createDmda(split);
  sh.exchange([&](std::size_t q) { return double(sh.row[q]); });

  // The lattice path's stencil and weights (lattice_detect.hpp, stencil.hpp).
  const std::array<double, 3> w = poresph::detail::latticePairWeights(p.dim, p.dx, s.h_factor * p.dx, volume, s.D_e);
  std::vector<Offset> stencil;
  for (const StencilOffset& o : interactionStencil(p.dim, 1.0))  // h <= dx: the 3^d cube at most
    if (w[std::size_t(o.r2 - 1)] != 0.0) stencil.push_back({o.d, w[std::size_t(o.r2 - 1)]});

  detail::SplitCsr csr;
  csr.reset(sh.first, sh.owned, stencil.size() + 1);
  std::vector<double> source(std::size_t(sh.owned), 0.0), outlet(std::size_t(sh.owned), 0.0);
  collectively([&] {
    const PetscScalar* ghost = nullptr;
    check(VecGetArrayRead(sh.local, &ghost), "VecGetArrayRead");
    PetscInt l_row = 0;
    for (int k = sh.box.lo[2]; k < sh.box.hi[2]; ++k)
      for (int j = sh.box.lo[1]; j < sh.box.hi[1]; ++j)
        for (int i = sh.box.lo[0]; i < sh.box.hi[0]; ++i) {
          const PetscInt me = sh.row[sh.boxIndex(i, j, k)];
          if (me < 0) continue;
          csr.beginRow(me, 0.0);
          double diag = 0.0;
          for (const Offset& o : stencil) {
            std::array<int, 3> c{i + o.d[0], j + o.d[1], k + o.d[2]};
            const Share::Neighbour kind = sh.reach(c);
            if (kind == Share::Neighbour::None) continue;
            if (kind != Share::Neighbour::Site) {
              diag += o.w;
              (kind == Share::Neighbour::Inlet ? source : outlet)[std::size_t(l_row)] += o.w;
              continue;
            }
            const PetscInt col = PetscInt(ghost[sh.ghostIndex(c)]);
            // Where this rank read the site itself, the owner's number must agree with what it read.
            if (sh.sites.read.contains(c[0], c[1], c[2]) && (col >= 0) != sh.sites.fluid(c[0], c[1], c[2]))
              throw MediumError(path + ": the ranks read different sites at (" + std::to_string(c[0]) + ", " +
                                std::to_string(c[1]) + ", " + std::to_string(c[2]) + ") (the file changed while read?)");
            if (col < 0) continue;
            diag += o.w;
            csr.add(col, -o.w);
          }
          csr.add(me, diag);
          csr.endRow();
          ++l_row;
        }
    check(VecRestoreArrayRead(sh.local, &ghost), "VecRestoreArrayRead");
    return 0;
  });
  sh.releaseVectors();
  sh.sites.site_fluid = std::vector<std::uint8_t>();
  Mat A = csr.create();
  struct DestroyAll {
    Mat& A;
    Vec b = nullptr, x = nullptr;
    ~DestroyAll() {
      VecDestroy(&x);
      VecDestroy(&b);
      MatDestroy(&A);
    }
  } objects{A};
  check(MatCreateVecs(A, &objects.x, &objects.b), "MatCreateVecs");
  {
    PetscScalar* bv = nullptr;
    check(VecGetArray(objects.b, &bv), "VecGetArray");
    for (PetscInt q = 0; q < sh.owned; ++q) bv[q] = source[std::size_t(q)];  // the inlet layer held at 1
    check(VecRestoreArray(objects.b, &bv), "VecRestoreArray");
    check(VecSet(objects.x, 0.0), "VecSet");
  }
  out.stats.assembly_seconds = since(t_assembly);

  SystemSolve solved;
  {
    detail::KspSolve ksp(A, out.stats);
    const PetscInt max_it = PetscInt(s.max_iterations > 0 ? s.max_iterations : 1000);  // the lattice path's default
    solved = ksp.solve(objects.b, objects.x, s.tolerance, max_it, out.stats);
  }
  r.iterations = solved.iterations;
  r.residual = solved.residual;
  r.setup_seconds = out.stats.assembly_seconds + out.stats.setup_seconds;
  r.solve_seconds = out.stats.solve_seconds;
  if (!solved.converged)
    throw std::runtime_error("steady CG did not converge: residual " + std::to_string(solved.residual) + " after " +
                             std::to_string(solved.iterations) + " iterations" +
                             (solved.failure.empty() ? "" : " (" + solved.failure + ")"));

  // Outlet flow (what the outlet layer takes from the owned sites beside it) and the pair flux
  // moments of the built-in's pairFlux, over owned sites, then summed over the ranks.
  const auto t_flux = Clock::now();
  const PetscScalar* xv = nullptr;
  check(VecGetArrayRead(objects.x, &xv), "VecGetArrayRead");
  std::vector<double> x_box(sh.box.sites(), 0.0);
  for (std::size_t q = 0; q < x_box.size(); ++q)
    if (sh.row[q] >= 0) x_box[q] = xv[sh.row[q] - sh.first];
  check(VecRestoreArrayRead(objects.x, &xv), "VecRestoreArrayRead");
  // The neighbours' row numbers (which of them are fluid) beside their solution values.
  sh.exchange([&](std::size_t q) { return double(sh.row[q]); });
  Vec rows_local = nullptr;
  check(VecDuplicate(sh.local, &rows_local), "VecDuplicate");
  check(VecCopy(sh.local, rows_local), "VecCopy");
  sh.exchange([&](std::size_t q) { return x_box[q]; });  // sh.local: the solution
  double sums_flux[4] = {0, 0, 0, 0}, flux_all[4] = {0, 0, 0, 0};
  {
    const PetscScalar *xg = nullptr, *rows_g = nullptr;
    check(VecGetArrayRead(sh.local, &xg), "VecGetArrayRead");
    check(VecGetArrayRead(rows_local, &rows_g), "VecGetArrayRead");
    PetscInt l_row = 0;
    for (int k = sh.box.lo[2]; k < sh.box.hi[2]; ++k)
      for (int j = sh.box.lo[1]; j < sh.box.hi[1]; ++j)
        for (int i = sh.box.lo[0]; i < sh.box.hi[0]; ++i) {
          const std::size_t q = sh.boxIndex(i, j, k);
          if (sh.row[q] < 0) continue;
          const double xs = x_box[q];
          sums_flux[3] += outlet[std::size_t(l_row)] * xs;
          for (const Offset& o : stencil) {
            std::array<int, 3> c{i + o.d[0], j + o.d[1], k + o.d[2]};
            const Share::Neighbour kind = sh.reach(c);
            double u = 0.0;  // a pair of unknowns is met from both ends
            if (kind == Share::Neighbour::Inlet) u = 1.0 - xs;
            else if (kind == Share::Neighbour::Outlet) u = -xs;
            else if (kind == Share::Neighbour::Site && rows_g[sh.ghostIndex(c)] >= 0) u = 0.5 * (xg[sh.ghostIndex(c)] - xs);
            for (int b = 0; b < 3; ++b) sums_flux[b] += o.w * o.d[std::size_t(b)] * p.dx * u;
          }
          ++l_row;
        }
    check(VecRestoreArrayRead(rows_local, &rows_g), "VecRestoreArrayRead");
    check(VecRestoreArrayRead(sh.local, &xg), "VecRestoreArrayRead");
  }
  VecDestroy(&rows_local);
  MPI_Allreduce(sums_flux, flux_all, 4, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  const double area = p.columnVolume() / p.length();
  r.flux = volume * flux_all[3] / area;
  r.flux_seconds = since(t_flux);
  r.connected = r.flux > 0.0;
  const double axial = volume * flux_all[p.axis];
  if (axial != 0.0)
    for (int b = 0; b < p.dim; ++b) r.flux_direction[std::size_t(b)] = volume * flux_all[b] / axial;
  r.tau = steadyTau(r.porosity_open, r.flux_open, r.flux);
  r.wall_seconds = since(start);
  return out;
}

}  // namespace poresph::petsc
