// Monte-Carlo oriented plate media; see plate_medium.hpp.
#include "poresph/geom/plate_medium.hpp"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "poresph/geom/voxelise.hpp"

namespace poresph::geom {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

void checkRange(const LengthRange& r, const char* name) {
  if (!(r.min > 0.0) || !std::isfinite(r.max))
    throw std::invalid_argument(std::string(name) + ": lengths must be positive");
  if (r.min > r.max) {
    std::ostringstream m;
    m << name << ": min " << r.min * 1e3 << " mm exceeds max " << r.max * 1e3 << " mm";
    throw std::invalid_argument(m.str());
  }
}

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

using RngPtr = std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)>;

}  // namespace

void validate(const PlateSettings& s) {
  if (!(s.angle_deg >= 0.0 && s.angle_deg <= 90.0))
    throw std::invalid_argument("angle: must lie in [0, 90] degrees, got " + num(s.angle_deg));
  if (s.count == 0 && !(s.target_porosity > 0.0 && s.target_porosity < 1.0))
    throw std::invalid_argument("porosity: must lie in (0, 1), got " + num(s.target_porosity));
  if (s.count < 0) throw std::invalid_argument("count: must be >= 0 (0 = tune to the target porosity)");
  if (s.max_count < 1) throw std::invalid_argument("max-count: must be >= 1");
  if (!std::isfinite(s.azimuth_deg) || !std::isfinite(s.spin_deg))
    throw std::invalid_argument("azimuth/spin: must be finite angles");
  checkRange(s.length, "plate-length");
  checkRange(s.width, "plate-width");
  checkRange(s.thickness, "plate-thickness");
  if (!(s.dx > 0.0)) throw std::invalid_argument("dx: must be a positive length");
  for (int a = 0; a < 3; ++a)
    if (!(s.size[a] > 0.0) || !std::isfinite(s.size[a]))
      throw std::invalid_argument("size: every column extent must be a positive length");
  checkResolution(s.thickness.min, s.dx, "plate thickness");
}

Cuboid orientedPlate(const Vec3& centre, double length, double width, double thickness, double angle_deg,
                     double azimuth_deg, double spin_deg) {
  const double A = angle_deg * kDeg, az = azimuth_deg * kDeg, sp = spin_deg * kDeg;
  const Vec3 s{std::cos(az), std::sin(az), 0.0};  // strike: horizontal line in the plate plane
  const Vec3 h{-s[1], s[0], 0.0};                 // e_z x s: horizontal, normal to the strike
  const Vec3 n{std::cos(A) * h[0], std::cos(A) * h[1], std::sin(A)};
  const Vec3 d = cross(n, s);                     // dip direction, in the plate plane
  Cuboid c;
  c.centre = centre;
  for (int e = 0; e < 3; ++e) c.axis[0][e] = std::cos(sp) * s[e] + std::sin(sp) * d[e];
  c.axis[1] = cross(n, c.axis[0]);
  c.axis[2] = n;
  c.half = {0.5 * length, 0.5 * width, 0.5 * thickness};
  return c;
}

PlateMedium makePlateMedium(const PlateSettings& s) {
  validate(s);
  PlateMedium out;
  out.warning = checkResolution(s.thickness.min, s.dx, "plate thickness");
  out.mask = makeLattice(3, s.size, s.dx);
  SolidMask& mask = out.mask;
  const double sites = double(mask.sites());

  // Centre region: the actual column, dilated by the largest plate's circumradius by default;
  // along periodic axes exactly one period (the wrap covers the faces).
  const double R = s.centres == CentreRegion::Dilated
                       ? 0.5 * std::sqrt(s.length.max * s.length.max + s.width.max * s.width.max +
                                         s.thickness.max * s.thickness.max)
                       : 0.0;
  Vec3 lo, hi;
  for (int a = 0; a < 3; ++a) {
    const double r = s.periodic[a] ? 0.0 : R;
    lo[a] = -r;
    hi[a] = mask.dims[a] * mask.dx + r;
  }

  RngPtr rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(rng.get(), static_cast<unsigned long>(s.seed));
  auto drawPlate = [&]() {
    Vec3 c;
    for (int a = 0; a < 3; ++a) c[a] = gsl_ran_flat(rng.get(), lo[a], hi[a]);
    const double L = gsl_ran_flat(rng.get(), s.length.min, s.length.max);
    const double W = gsl_ran_flat(rng.get(), s.width.min, s.width.max);
    const double T = gsl_ran_flat(rng.get(), s.thickness.min, s.thickness.max);
    const double az = s.random_azimuth ? gsl_ran_flat(rng.get(), 0.0, 360.0) : s.azimuth_deg;
    const double sp = s.random_spin ? gsl_ran_flat(rng.get(), 0.0, 180.0) : s.spin_deg;
    return orientedPlate(c, L, W, T, s.angle_deg, az, sp);
  };

  std::size_t solid = 0;
  std::vector<std::size_t> changed;
  const long limit = s.count > 0 ? s.count : s.max_count;
  bool reached = false;
  for (long k = 1; k <= limit; ++k) {
    const double before = 1.0 - double(solid) / sites;
    out.plates.push_back(drawPlate());
    changed.clear();
    const std::size_t added = addCuboid(mask, out.plates.back(), &changed, s.periodic);
    solid += added;
    if (added) ++out.plates_in_column;
    if (s.count > 0) continue;
    const double now = 1.0 - double(solid) / sites;
    if (now > s.target_porosity) continue;
    reached = true;
    if (std::abs(before - s.target_porosity) < std::abs(now - s.target_porosity)) {
      for (std::size_t idx : changed) mask.solid[idx] = 0;  // one plate fewer is closer: undo it
      solid -= added;
      if (added) --out.plates_in_column;
      out.plates.pop_back();
    }
    break;
  }
  if (s.count == 0 && !reached) {
    std::ostringstream m;
    m << "porosity: target " << s.target_porosity << " not reached with " << s.max_count
      << " plates (reached " << 1.0 - double(solid) / sites << "); raise --max-count or the target";
    throw std::invalid_argument(m.str());
  }
  if (s.count == 0 && solid == 0) {
    std::ostringstream m;
    m << "porosity: target " << s.target_porosity
      << " is closer to an empty column than to one plate; lower it or use a larger column";
    throw std::invalid_argument(m.str());
  }
  out.porosity = 1.0 - double(solid) / sites;
  return out;
}

}  // namespace poresph::geom
