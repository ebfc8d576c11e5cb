// packSpheres: the protocol of docs/DEM.md. Insert a loose cloud, settle under gravity, compress
// with a rigid plate to the target column porosity, hold the plate and relax.
#include "poresph/geom/sphere_pack.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>
#include <utility>

#include "dem_engine.hpp"
#include "dem_setup.hpp"
#include "dem_volume.hpp"

namespace poresph::geom {

namespace {
constexpr double kPi = 3.14159265358979323846;

int roundUp10(double n) { return 10 * static_cast<int>(std::ceil(n / 10.0)); }

// Spheres needed to add a loose layer d_max thick on top of the column (solid fraction 0.5).
double topLayerSpheres(const PackSettings& s) { return 0.5 * s.box_x * s.box_y * s.d_max / dem::meanSphereVolume(s); }

std::string fmt(double v, int precision = 4) {
  std::ostringstream os;
  os.precision(precision);
  os << v;
  return os.str();
}

class Protocol {
 public:
  Protocol(const PackSettings& s, const std::function<void(const std::string&)>& progress, dem::Cloud cloud)
      : s_(s), progress_(progress), cloud_(std::move(cloud)) {
    lo_ = {0, 0, s.column_z0};
    hi_ = {s.box_x, s.box_y, s.column_z0 + s.column_height};
    volume_ = s.box_x * s.box_y * s.column_height;
  }

  PackResult run();

 private:
  void say(const std::string& m) const {
    if (progress_) progress_(m);
  }
  std::vector<Sphere> spheres() const {
    std::vector<Sphere> out(engine_->size());
    for (std::size_t i = 0; i < out.size(); ++i)
      out[i] = {{engine_->positions()[i].x(), engine_->positions()[i].y(), engine_->positions()[i].z()},
                engine_->radii()[i]};
    return out;
  }
  double porosityExact() const {
    const double solid = s_.periodic_sides ? dem::solidVolumePeriodicSlab(spheres(), s_.box_x, s_.box_y, lo_[2], hi_[2])
                                           : solidVolumeInBox(spheres(), lo_, hi_);
    return 1.0 - solid / volume_;
  }
  // Slab caps only (no wall caps, no lenses): within ~1e-4 of the exact value, for the control loop
  // (with periodic sides there are no wall caps to miss).
  double porosityFast() const {
    double v = 0;
    for (std::size_t i = 0; i < engine_->size(); ++i)
      v += dem::sphereSlabVolume(engine_->positions()[i].z(), engine_->radii()[i], lo_[2], hi_[2]);
    return 1.0 - v / volume_;
  }
  double keRatio() const { return engine_->kineticEnergy() / energy_scale_; }
  // Lowest of the highest sphere tops over d_max-wide patches of the floor: the bed's surface.
  double surfaceHeight() const;
  void setup();
  void settle(PackResult& r);
  bool relax(bool servo, double t_end, double stop_below = -1.0);
  void compress(PackResult& r);

  const PackSettings& s_;
  const std::function<void(const std::string&)>& progress_;
  Vec3 lo_, hi_;
  double volume_ = 0, energy_scale_ = 0, fall_time_ = 0, hold_time_ = 0;
  dem::Cloud cloud_;
  std::unique_ptr<dem::Engine> engine_;
};

double Protocol::surfaceHeight() const {
  const int nx = std::max(1, static_cast<int>(s_.box_x / s_.d_max)), ny = std::max(1, static_cast<int>(s_.box_y / s_.d_max));
  std::vector<double> top(static_cast<std::size_t>(nx) * ny, 0.0);
  for (std::size_t i = 0; i < engine_->size(); ++i) {
    const auto& x = engine_->positions()[i];
    const int ix = std::clamp(static_cast<int>(x.x() / s_.box_x * nx), 0, nx - 1);
    const int iy = std::clamp(static_cast<int>(x.y() / s_.box_y * ny), 0, ny - 1);
    auto& t = top[static_cast<std::size_t>(iy) * nx + ix];
    t = std::max(t, x.z() + engine_->radii()[i]);
  }
  return *std::min_element(top.begin(), top.end());
}

void Protocol::setup() {
  const dem::Cloud& cloud = cloud_;
  const double rmax = 0.5 * s_.d_max, rmin = 0.5 * s_.d_min;
  const double mmax = s_.density * 4.0 / 3.0 * kPi * rmax * rmax * rmax;
  const double mmin = s_.density * 4.0 / 3.0 * kPi * rmin * rmin * rmin;
  const double vref = std::sqrt(2.0 * s_.gravity * cloud.height);
  dem::Params p;
  // Undamped wall impact of a d_max sphere at vref: overlap = vref sqrt(m / k_n) = impact_overlap r_max.
  const double k_impact = mmax * std::pow(vref / (s_.impact_overlap * rmax), 2);
  // At rest, a contact under the plate pressure plus the bed's weight (force ~ p d_max^2) should
  // overlap by no more than 0.2 % of r_min.
  double solid = 0;
  for (double r : cloud.radius) solid += 4.0 / 3.0 * kPi * r * r * r;
  const double load = s_.plate_pressure + s_.density * s_.gravity * solid / (s_.box_x * s_.box_y);
  const double k_static = load * s_.d_max * s_.d_max / (0.002 * rmin);
  p.kn = s_.normal_stiffness > 0 ? s_.normal_stiffness : std::max(k_impact, k_static);
  p.kt = s_.tangential_ratio * p.kn;
  p.mu = s_.friction;
  p.mu_wall = s_.wall_friction;
  const double le = std::log(s_.restitution);
  p.zeta = -le / std::sqrt(kPi * kPi + le * le);
  // Shortest collision: two d_min spheres, effective mass m_min / 2, damped frequency.
  const double tc = kPi * std::sqrt(0.5 * mmin / p.kn) / std::sqrt(1.0 - p.zeta * p.zeta);
  p.dt = s_.time_step_fraction * tc;
  p.gravity = s_.gravity;
  p.box_x = s_.box_x;
  p.box_y = s_.box_y;
  p.skin = 0.1 * s_.d_min;
  p.local_damping = s_.local_damping;
  p.periodic_sides = s_.periodic_sides;
  engine_ = std::make_unique<dem::Engine>(cloud.centre, cloud.radius, s_.density, p);
  energy_scale_ = engine_->energyScale();
  fall_time_ = std::sqrt(2.0 * cloud.height / s_.gravity);
  hold_time_ = std::max(2e-3, 500.0 * tc);
  say("DEM: " + std::to_string(s_.count) + " spheres, cloud " + fmt(cloud.height * 1e3) + " mm tall, k_n = " +
      fmt(p.kn) + " N/m, collision time " + fmt(tc) + " s, dt = " + fmt(p.dt) + " s");
}

void Protocol::settle(PackResult& r) {
  const long check = 20;
  const double history_dt = 1e-3;
  r.ke_history_dt = history_dt;
  double next_history = 0, next_report = 0.1;
  const double t_end = s_.max_time;
  for (;;) {
    for (long k = 0; k < check; ++k) engine_->step();
    const double t = engine_->time(), ratio = keRatio();
    if (t >= next_history) {
      r.ke_history.push_back(ratio);
      next_history += history_dt;
    }
    if (t >= next_report) {
      say("settling: t = " + fmt(t, 3) + " s, kinetic-energy ratio " + fmt(ratio, 3));
      next_report += 0.1;
    }
    if (t > fall_time_ && ratio < s_.settle_threshold) break;
    if (t > t_end)
      throw PackError("sphere packing: the bed did not settle within max_time = " + fmt(s_.max_time) +
                      " s (kinetic-energy ratio " + fmt(ratio, 3) + " > " + fmt(s_.settle_threshold, 3) +
                      "): raise max_time or settle_threshold, or lower restitution");
  }
  r.settle_steps = engine_->steps();
  r.porosity_settled = porosityExact();
  r.max_overlap_settled = engine_->contactStats().max_overlap;
  say("settled: t = " + fmt(engine_->time(), 3) + " s, " + std::to_string(r.settle_steps) +
      " steps, column porosity " + fmt(r.porosity_settled) + ", bed top " + fmt(engine_->maxTop() * 1e3) + " mm");
}

// Run until the bed is at rest (kinetic-energy ratio below the threshold, at least hold_time_) and,
// with `servo`, the plate carries its set pressure: plate speed proportional to the force error,
// capped at plate_speed. The plate never enters the column, so the column stays filled.
// Returns false, at once, if the column porosity drops to stop_below first.
bool Protocol::relax(bool servo, double t_end, double stop_below) {
  const double force = s_.plate_pressure * s_.box_x * s_.box_y, column_top = hi_[2];
  const double t0 = engine_->time();
  double next_report = t0 + 0.05;
  for (long block = 0;; ++block) {
    for (int k = 0; k < 20; ++k) {
      engine_->plate_v = servo ? -s_.plate_speed * std::clamp(1.0 - engine_->plateForce() / force, -1.0, 1.0) : 0.0;
      engine_->step();
      if (engine_->plate_z < column_top) engine_->plate_z = column_top;
    }
    const double t = engine_->time();
    if (porosityFast() <= stop_below) return false;
    if (block % 10 == 0) {
      const double worst = engine_->contactStats().max_overlap;
      if (worst > s_.max_overlap_limit)
        throw PackError("sphere packing: compression jammed at column porosity " + fmt(porosityFast()) +
                        " (an overlap reached " + fmt(worst, 3) + " of the radius > max_overlap_limit " +
                        fmt(s_.max_overlap_limit, 3) + "): lower plate_pressure, or ask for a higher target porosity");
    }
    if (t >= next_report) {
      say("compressing: plate at " + fmt(engine_->plate_z * 1e3, 5) + " mm, column porosity " + fmt(porosityFast()) +
          ", plate pressure " + fmt(engine_->plateForce() / (s_.box_x * s_.box_y), 3) + " Pa");
      next_report += 0.05;
    }
    if (t > t_end)
      throw PackError("sphere packing: compression did not come to rest within max_time = " + fmt(s_.max_time) +
                      " s (column porosity " + fmt(porosityFast()) + "): raise max_time or settle_threshold");
    const bool loaded = !servo || std::abs(engine_->plateForce() - force) < 0.2 * force ||
                        engine_->plate_z <= column_top;
    if (t - t0 >= hold_time_ && loaded && keRatio() < s_.settle_threshold) return true;
  }
}

// The plate presses on the bed at plate_pressure; friction (sphere and wall alike) is lowered in
// steps, the bed relaxing after each, until the column porosity is on target; then friction is
// restored and the plate held where it is while the bed relaxes once more.
void Protocol::compress(PackResult& r) {
  const double target = s_.target_porosity, tol = s_.porosity_tolerance;
  const double column_top = hi_[2];
  auto shortOfSpheres = [&](double porosity) {
    const double need = s_.count * (1.0 - target) / (1.0 - porosity) + topLayerSpheres(s_);
    return PackError("sphere packing: the bed is too short for the " + fmt(s_.column_height * 1e3) +
                     " mm column at porosity " + fmt(target) + " (reached " + fmt(porosity) +
                     " with the plate at the column top): more spheres: about " + std::to_string(roundUp10(need)) +
                     " needed, or a shorter column or higher target porosity");
  };
  if (r.porosity_settled < target - tol)
    throw PackError("sphere packing: the settled bed is already denser than the target (column porosity " +
                    fmt(r.porosity_settled) + " < " + fmt(target) +
                    "): raise friction for a looser bed, or ask for a target of at most " +
                    fmt(r.porosity_settled, 3) + " (compression only lowers porosity)");
  if (engine_->maxTop() < column_top) throw shortOfSpheres(r.porosity_settled);

  const long start_steps = engine_->steps();
  const double t_end = engine_->time() + s_.max_time;
  engine_->plate_on = true;
  engine_->plate_z = engine_->maxTop() + 0.05 * s_.d_min;
  double fraction = 1.0, step = s_.friction_step, last = r.porosity_settled;
  const double floor = s_.friction > 0 ? s_.compression_friction / s_.friction : 0.0;
  for (;;) {
    engine_->setFriction(fraction * s_.friction, fraction * s_.wall_friction);
    // A friction step can set off an avalanche: restoring full friction the moment the porosity
    // comes within half the tolerance of the target arrests it, and the plate holds from there.
    if (!relax(true, t_end, target + 0.5 * tol)) {
      engine_->setFriction(s_.friction, s_.wall_friction);
      relax(false, t_end);
      step *= 0.5;
    }
    const double phi = porosityExact();
    say("compression stage: friction x " + fmt(fraction, 3) + ", column porosity " + fmt(phi) + ", plate at " +
        fmt(engine_->plate_z * 1e3, 5) + " mm");
    if (phi <= target + tol) {
      if (phi < target - tol)
        throw PackError("sphere packing: compression overshot the target (column porosity " + fmt(phi) + " < " +
                        fmt(target) + " - " + fmt(tol, 3) +
                        "): lower friction_step or plate_pressure, or raise porosity_tolerance");
      break;
    }
    if (engine_->plate_z <= column_top) throw shortOfSpheres(phi);
    if (fraction <= floor)
      throw PackError("sphere packing: even at the lowest compression friction (" + fmt(floor * s_.friction, 3) +
                      ") the column porosity stays at " + fmt(phi) + " > " + fmt(target) +
                      ": raise plate_pressure, lower compression_friction, or ask for a higher target porosity");
    // Closing in: gentler steps (not after the first stage, whose drop is the plate's arrival).
    if (fraction < 1.0 && last - phi > 0.5 * (phi - target)) step *= 0.5;
    last = phi;
    fraction = std::max(floor, fraction - step);
  }
  engine_->setFriction(s_.friction, s_.wall_friction);
  relax(false, t_end);
  r.compress_steps = engine_->steps() - start_steps;
}

PackResult Protocol::run() {
  const auto wall0 = std::chrono::steady_clock::now();
  setup();
  PackResult r;
  settle(r);
  if (s_.target_porosity > 0) {
    compress(r);
  } else if (surfaceHeight() < hi_[2]) {
    throw PackError("sphere packing: the settled bed (surface at " + fmt(surfaceHeight() * 1e3) +
                    " mm) does not fill the column up to " + fmt(hi_[2] * 1e3) + " mm: more spheres: about " +
                    std::to_string(roundUp10(spheresNeeded(s_))) + " needed, or a shorter column");
  }
  r.spheres = spheres();
  r.column_lo = lo_;
  r.column_hi = hi_;
  r.porosity_column = porosityExact();
  const dem::ContactStats cs = engine_->contactStats();
  r.mean_overlap = cs.mean_overlap;
  r.max_overlap = cs.max_overlap;
  r.coordination = cs.coordination;
  r.kinetic_energy_ratio = keRatio();
  r.bed_top = engine_->maxTop();
  r.plate_z = engine_->plate_on ? engine_->plate_z : 0.0;
  r.plate_pressure = engine_->plate_on ? engine_->plateForce() / (s_.box_x * s_.box_y) : 0.0;
  r.normal_stiffness = engine_->stiffness();
  r.time_step = engine_->timeStep();
  r.steps = engine_->steps();
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  say("packed: column porosity " + fmt(r.porosity_column) + ", max overlap " + fmt(r.max_overlap, 3) +
      ", coordination " + fmt(r.coordination, 3) + ", " + std::to_string(r.steps) + " steps, " +
      fmt(r.wall_seconds, 3) + " s");
  return r;
}
}  // namespace

PackResult packSpheres(const PackSettings& settings, const std::function<void(const std::string&)>& progress) {
  dem::validate(settings);
  dem::Cloud cloud = dem::makeCloud(settings);
  if (settings.target_porosity > 0) {
    const double least = dem::closePackingPorosity(cloud.radius);
    if (settings.target_porosity < least - settings.porosity_tolerance)
      throw PackError("sphere packing: target porosity " + fmt(settings.target_porosity) +
                      " is out of reach: random close packing of these diameters leaves " + fmt(least, 3) +
                      " and compression packs no closer; ask for a target of at least " + fmt(least, 3));
    // Necessary condition, checked before any simulation: the spheres must hold the column's solid.
    const double need = (1.0 - settings.target_porosity) * settings.box_x * settings.box_y * settings.column_height;
    double solid = 0;
    for (double r : cloud.radius) solid += 4.0 / 3.0 * kPi * r * r * r;
    if (solid < need)
      throw PackError("sphere packing: " + std::to_string(settings.count) + " spheres hold " + fmt(solid * 1e9) +
                      " mm^3 of solid but the column at porosity " + fmt(settings.target_porosity) + " needs " +
                      fmt(need * 1e9) + " mm^3: more spheres: about " +
                      std::to_string(std::max(spheresNeeded(settings), roundUp10(settings.count * need / solid))) +
                      " needed, or a shorter column or higher target porosity");
  }
  return Protocol(settings, progress, std::move(cloud)).run();
}

int spheresNeeded(const PackSettings& s) {
  dem::validate(s);
  const double porosity = s.target_porosity > 0 ? s.target_porosity : 0.40;
  const double solid = (1.0 - porosity) * s.box_x * s.box_y * s.column_height;
  return roundUp10(solid / dem::meanSphereVolume(s) + topLayerSpheres(s));
}

}  // namespace poresph::geom
