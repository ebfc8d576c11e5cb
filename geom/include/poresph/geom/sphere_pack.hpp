#pragma once
/// \file sphere_pack.hpp
/// Gravity-packed, plate-compressed sphere columns by a discrete-element simulation (DEM).
///
/// Polydisperse spheres are inserted without overlap as a loose cloud in a box with a rigid floor
/// (z = 0) and rigid (or periodic, `periodic_sides`) side walls; they fall under gravity and settle (linear spring-dashpot contacts
/// with Coulomb friction, docs/DEM.md). A rigid plate then moves down and presses on the bed at a
/// set pressure while the friction is lowered in steps, so the bed compacts, until the porosity of
/// the sampled column reaches the target; then friction is restored, the plate holds its position
/// and the bed relaxes under it.
/// Deterministic: the same settings (seed included) give bit-identical spheres.
///
/// \code
///   poresph::geom::PackSettings s;      // paper defaults: 12 x 12 mm box, 17.5 mm column, n = 0.45
///   s.count = 480; s.seed = 7;
///   auto r = poresph::geom::packSpheres(s, [](const std::string& m) { std::cerr << m << '\n'; });
///   poresph::geom::writeSpheresCsv("spheres.csv", r, s);
/// \endcode
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "poresph/geom/shapes.hpp"

namespace poresph::geom {

/// Everything that defines a packing. Lengths in m, times in s, SI throughout.
struct PackSettings {
  int count = 400;                        ///< number of spheres
  double d_min = 1.0e-3, d_max = 2.5e-3;  ///< diameter range [m]
  /// Diameter distribution: "uniform" (number-uniform in diameter), "volume-uniform" (solid volume
  /// uniform in diameter: a straight-line grading curve, number density ~ d^-3), "lognormal"
  /// (median sqrt(d_min d_max), log-standard deviation `lognormal_sigma`, truncated to the range).
  std::string distribution = "uniform";
  double lognormal_sigma = 0.0;           ///< <= 0: ln(d_max / d_min) / 4
  double box_x = 12e-3, box_y = 12e-3;    ///< box cross-section [m]; floor at z = 0
  double column_z0 = 0.0;                 ///< sampled column bottom [m] (0: from the floor)
  double column_height = 17.5e-3;         ///< sampled column: z in [column_z0, column_z0 + column_height]
  /// Periodic sides instead of side walls: x and y wrap with periods box_x, box_y (each must exceed
  /// 2 (d_max + 0.1 d_min), so that a pair meets through one image only); floor and plate kept.
  /// Centres stay in [0, box); a sphere crossing a side reappears on the opposite one.
  bool periodic_sides = false;
  double target_porosity = 0.45;          ///< porosity of the sampled column after compression; <= 0: no compression
  double porosity_tolerance = 0.002;      ///< the compression stops within this of the target
  std::uint64_t seed = 1;

  // Contact law: linear spring-dashpot, tangential spring with Coulomb slip (docs/DEM.md).
  double density = 2500.0;                ///< solid density [kg/m^3] (glass)
  double gravity = 9.81;                  ///< [m/s^2], along -z
  double normal_stiffness = 0.0;          ///< k_n [N/m]; <= 0: automatic (docs/DEM.md; see `impact_overlap`)
  double impact_overlap = 0.05;           ///< automatic k_n: a d_max sphere hitting a wall at the free-fall
                                          ///< speed from the cloud top overlaps by this fraction of its radius
  double tangential_ratio = 2.0 / 7.0;    ///< k_t / k_n (2/7: equal normal and tangential frequencies)
  double friction = 0.5;                  ///< sphere-sphere Coulomb friction coefficient
  double wall_friction = 0.5;             ///< sphere-wall (floor, sides, plate) friction coefficient
  double restitution = 0.5;               ///< normal coefficient of restitution, in (0, 1]
  double local_damping = 0.0;             ///< Cundall's local damping (PFC's default is 0.7), in [0, 1)
  double time_step_fraction = 0.1;        ///< dt = this x the shortest collision time (two d_min spheres)

  // Protocol.
  double cloud_fraction = 0.25;           ///< solid fraction of the initial loose cloud
  double settle_threshold = 1e-6;         ///< settled when KE / sum(m g r) drops below this
  double plate_pressure = 1000.0;         ///< the plate is servo-controlled to this pressure [Pa]
  double plate_speed = 0.01;              ///< the servo's top plate speed [m/s]
  double compression_friction = 0.0;      ///< the compression never lowers friction below this
  double friction_step = 0.1;             ///< compression lowers friction in steps of this fraction of it
                                          ///< (halved when a step closes over half the porosity gap)
  double max_overlap_limit = 0.05;        ///< compression gives up when a contact overlap exceeds this x radius
  double max_time = 20.0;                 ///< simulated-time budget per phase [s]
};

/// The packing and its statistics, all measured at the end (plate held, bed relaxed).
struct PackResult {
  std::vector<Sphere> spheres;
  Vec3 column_lo{0, 0, 0}, column_hi{0, 0, 0};  ///< the sampled column box
  double porosity_column = 0.0;      ///< exact (analytic sphere-box volumes, lens overlaps removed)
  double porosity_settled = 0.0;     ///< the same, after settling and before compression
  double mean_overlap = 0.0, max_overlap = 0.0;  ///< relative to the smaller radius of each contact (walls included)
  double max_overlap_settled = 0.0;  ///< max overlap after settling, before compression
  double coordination = 0.0;         ///< mean sphere-sphere contacts per sphere
  double kinetic_energy_ratio = 0.0; ///< KE / sum(m g r) at the end
  double bed_top = 0.0;              ///< highest sphere top [m]
  double plate_z = 0.0;              ///< final plate height [m] (0 without compression)
  double plate_pressure = 0.0;       ///< final plate force / box area [Pa]
  double normal_stiffness = 0.0;     ///< k_n used [N/m]
  double time_step = 0.0;            ///< dt used [s]
  std::vector<double> ke_history;    ///< kinetic-energy ratio during settling, every ke_history_dt
  double ke_history_dt = 0.0;        ///< [s]
  long steps = 0, settle_steps = 0, compress_steps = 0;
  double wall_seconds = 0.0;
};

/// Settings that cannot be met by the simulation (too few spheres, bed already denser than the
/// target, compression jammed, did not settle). The message says what to change.
struct PackError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Run the DEM: insert, settle, compress, relax. Throws std::invalid_argument naming a bad setting,
/// PackError when the target cannot be reached. `progress` receives one-line status messages.
PackResult packSpheres(const PackSettings& settings,
                       const std::function<void(const std::string&)>& progress = {});

/// Expected number of spheres needed to fill the sampled column at the target porosity, with a
/// margin for the loose top layer (an estimate from the mean sphere volume, not a guarantee).
int spheresNeeded(const PackSettings& settings);

/// Solid volume of spheres inside the box [lo, hi]: exact sphere-box intersections (analytic in
/// a slab, quadrature of exact circle-rectangle areas across side faces) minus sphere-sphere lens
/// overlaps whose centre lies in the box.
double solidVolumeInBox(const std::vector<Sphere>& spheres, const Vec3& lo, const Vec3& hi);

/// Write the spheres as CSV (x,y,z,radius in m) with '#' header lines holding the seed, settings and
/// statistics. Writes a temporary in the same directory, then renames; throws std::runtime_error.
void writeSpheresCsv(const std::string& path, const PackResult& result, const PackSettings& settings);

}  // namespace poresph::geom
