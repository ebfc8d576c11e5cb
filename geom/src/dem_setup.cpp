// Settings validation, diameter distributions and the initial cloud for the DEM packing.
#include "dem_setup.hpp"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace poresph::geom::dem {

namespace {
constexpr double kPi = 3.14159265358979323846;

[[noreturn]] void bad(const std::string& name, const std::string& rule, double value) {
  std::ostringstream os;
  os << "sphere packing: " << name << " must be " << rule << " (got " << value << ")";
  throw std::invalid_argument(os.str());
}

double sigmaOf(const PackSettings& s) {
  return s.lognormal_sigma > 0 ? s.lognormal_sigma : std::log(s.d_max / s.d_min) / 4.0;
}

using RngPtr = std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)>;

double drawDiameter(const PackSettings& s, gsl_rng* rng) {
  const double a = s.d_min, b = s.d_max;
  if (a == b) return a;
  if (s.distribution == "uniform") return a + (b - a) * gsl_rng_uniform(rng);
  if (s.distribution == "volume-uniform") {  // inverse CDF of the density ~ d^-3 on [a, b]
    const double u = gsl_rng_uniform(rng);
    return 1.0 / std::sqrt(1.0 / (a * a) - u * (1.0 / (a * a) - 1.0 / (b * b)));
  }
  // lognormal, truncated to [a, b] by rejection (the median lies inside, so acceptance is high)
  const double zeta = 0.5 * std::log(a * b), sigma = sigmaOf(s);
  for (;;) {
    const double d = gsl_ran_lognormal(rng, zeta, sigma);
    if (d >= a && d <= b) return d;
  }
}
}  // namespace

void validate(const PackSettings& s) {
  auto positive = [](const std::string& n, double v) {
    if (!(v > 0) || !std::isfinite(v)) bad(n, "> 0", v);
  };
  if (s.count <= 0) bad("count", "> 0", s.count);
  if (s.count > kMaxSpheres) {
    // docs/DEM.md: ~0.1 us per sphere-step and ~500k steps, i.e. ~0.06 s of CPU per sphere.
    std::ostringstream os;
    os << "sphere packing: count = " << s.count << " would need about " << s.count * 0.06 / 3600.0
       << " h of DEM (about 0.06 s CPU per sphere); accepted range 1 to " << kMaxSpheres;
    throw std::invalid_argument(os.str());
  }
  positive("d_min", s.d_min);
  if (!(s.d_max >= s.d_min) || !std::isfinite(s.d_max)) bad("d_max", ">= d_min", s.d_max);
  if (s.distribution != "uniform" && s.distribution != "volume-uniform" && s.distribution != "lognormal")
    throw std::invalid_argument("sphere packing: distribution must be uniform, volume-uniform or lognormal (got \"" +
                                s.distribution + "\")");
  if (!(s.box_x > s.d_max) || !std::isfinite(s.box_x)) bad("box_x", "> d_max", s.box_x);
  if (!(s.box_y > s.d_max) || !std::isfinite(s.box_y)) bad("box_y", "> d_max", s.box_y);
  if (s.periodic_sides) {
    // The engine's cut-off is d_max + skin (0.1 d_min): under half a period, one image per pair.
    const double least = 2.0 * (s.d_max + 0.1 * s.d_min);
    if (!(s.box_x > least)) bad("box_x", "> 2 (d_max + 0.1 d_min) = " + std::to_string(least) + " m with periodic sides", s.box_x);
    if (!(s.box_y > least)) bad("box_y", "> 2 (d_max + 0.1 d_min) = " + std::to_string(least) + " m with periodic sides", s.box_y);
  }
  if (!(s.column_z0 >= 0) || !std::isfinite(s.column_z0)) bad("column_z0", ">= 0", s.column_z0);
  positive("column_height", s.column_height);
  if (!(s.target_porosity < 1) || std::isnan(s.target_porosity))
    bad("target_porosity", "in (0, 1), or <= 0 for no compression", s.target_porosity);
  if (!(s.porosity_tolerance > 0 && s.porosity_tolerance <= 0.05))
    bad("porosity_tolerance", "in (0, 0.05]", s.porosity_tolerance);
  positive("density", s.density);
  positive("gravity", s.gravity);
  if (!std::isfinite(s.normal_stiffness)) bad("normal_stiffness", "finite (<= 0: automatic)", s.normal_stiffness);
  if (!(s.impact_overlap > 0 && s.impact_overlap <= 0.2)) bad("impact_overlap", "in (0, 0.2]", s.impact_overlap);
  positive("tangential_ratio", s.tangential_ratio);
  if (!(s.friction >= 0) || !std::isfinite(s.friction)) bad("friction", ">= 0", s.friction);
  if (!(s.wall_friction >= 0) || !std::isfinite(s.wall_friction)) bad("wall_friction", ">= 0", s.wall_friction);
  if (!(s.restitution > 0 && s.restitution <= 1)) bad("restitution", "in (0, 1]", s.restitution);
  if (!(s.local_damping >= 0 && s.local_damping < 1)) bad("local_damping", "in [0, 1)", s.local_damping);
  if (!(s.time_step_fraction > 0 && s.time_step_fraction <= 0.2))
    bad("time_step_fraction", "in (0, 0.2]", s.time_step_fraction);
  if (!(s.cloud_fraction > 0 && s.cloud_fraction <= 0.3)) bad("cloud_fraction", "in (0, 0.3]", s.cloud_fraction);
  positive("settle_threshold", s.settle_threshold);
  positive("plate_speed", s.plate_speed);
  positive("plate_pressure", s.plate_pressure);
  if (!(s.compression_friction >= 0 && s.compression_friction <= s.friction))
    bad("compression_friction", "in [0, friction]", s.compression_friction);
  if (!(s.friction_step > 0 && s.friction_step <= 1)) bad("friction_step", "in (0, 1]", s.friction_step);
  if (!(s.max_overlap_limit > 0 && s.max_overlap_limit <= 0.5))
    bad("max_overlap_limit", "in (0, 0.5]", s.max_overlap_limit);
  positive("max_time", s.max_time);
}

double closePackingPorosity(const std::vector<double>& radius) {
  const double n = double(radius.size());
  double mean = 0, m2 = 0, m3 = 0;
  for (double r : radius) mean += 2 * r / n;
  for (double r : radius) {
    const double e = 2 * r - mean;
    m2 += e * e / n;
    m3 += e * e * e / n;
  }
  const double delta = std::sqrt(m2) / mean;
  const double skew = m2 > 0 ? m3 / std::pow(m2, 1.5) : 0.0;
  const double phi = 0.634 + 0.0658 * delta + 0.0857 * skew * std::pow(delta, 1.5);
  return 1.0 - std::min(phi, 0.74);  // never denser than the densest sphere packing
}

double meanSphereVolume(const PackSettings& s) {
  const double a = s.d_min, b = s.d_max;
  double d3;  // <d^3>
  if (a == b) {
    d3 = a * a * a;
  } else if (s.distribution == "uniform") {
    d3 = (std::pow(b, 4) - std::pow(a, 4)) / (4.0 * (b - a));
  } else if (s.distribution == "volume-uniform") {
    d3 = (b - a) * 2.0 / (1.0 / (a * a) - 1.0 / (b * b));
  } else {  // truncated lognormal: Simpson's rule on [a, b]
    const double zeta = 0.5 * std::log(a * b), sigma = sigmaOf(s);
    const int n = 2000;
    double num = 0, den = 0;
    for (int k = 0; k <= n; ++k) {
      const double d = a + (b - a) * k / n;
      const double w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
      const double p = gsl_ran_lognormal_pdf(d, zeta, sigma);
      num += w * p * d * d * d;
      den += w * p;
    }
    d3 = num / den;
  }
  return kPi / 6.0 * d3;
}

Cloud makeCloud(const PackSettings& s) {
  RngPtr rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(rng.get(), static_cast<unsigned long>(s.seed));
  std::vector<double> radius(s.count);
  double solid = 0;
  for (auto& r : radius) {
    r = 0.5 * drawDiameter(s, rng.get());
    solid += 4.0 / 3.0 * kPi * r * r * r;
  }
  // Largest first: random sequential addition then reaches denser clouds before jamming.
  std::stable_sort(radius.begin(), radius.end(), std::greater<double>());

  Cloud c;
  c.radius = radius;
  c.height = solid / (s.cloud_fraction * s.box_x * s.box_y) + s.d_max;
  const double cell = s.d_max;
  const int nx = std::max(1, static_cast<int>(s.box_x / cell)), ny = std::max(1, static_cast<int>(s.box_y / cell));
  const double hx = s.box_x / nx, hy = s.box_y / ny;
  std::unordered_map<long, std::vector<int>> grid;
  auto key = [&](int ix, int iy, int iz) { return (static_cast<long>(iz) * ny + iy) * nx + ix; };
  auto index = [&](const V3& x, int& ix, int& iy, int& iz) {
    ix = std::clamp(static_cast<int>(x.x() / hx), 0, nx - 1);
    iy = std::clamp(static_cast<int>(x.y() / hy), 0, ny - 1);
    iz = static_cast<int>(x.z() / cell);
  };
  // The cells next to c along an axis of m cells, each once (periodic sides wrap; with m < 3 a
  // cell would otherwise be visited twice).
  auto neighbours = [&](int c0, int m) {
    std::vector<int> out;
    if (!s.periodic_sides) {
      for (int k = std::max(0, c0 - 1); k <= std::min(m - 1, c0 + 1); ++k) out.push_back(k);
      return out;
    }
    for (int k = c0 - 1; k <= c0 + 1; ++k) out.push_back((k % m + m) % m);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  };
  auto apart = [&](const V3& a, const V3& b) {  // b - a, nearest image with periodic sides
    V3 d = b - a;
    if (s.periodic_sides) {
      d.x() -= s.box_x * std::round(d.x() / s.box_x);
      d.y() -= s.box_y * std::round(d.y() / s.box_y);
    }
    return d;
  };
  // Walled: the sphere inside the box; periodic: anywhere in one period.
  const double margin = s.periodic_sides ? 0.0 : 1.0;
  for (int i = 0; i < s.count; ++i) {
    const double r = radius[i];
    for (int attempt = 0;; ++attempt) {
      if (attempt > 0 && attempt % 2000 == 0) c.height *= 1.1;  // no room: let the cloud grow upwards
      const V3 x(margin * r + (s.box_x - margin * 2 * r) * gsl_rng_uniform(rng.get()),
                 margin * r + (s.box_y - margin * 2 * r) * gsl_rng_uniform(rng.get()),
                 r + (c.height - 2 * r) * gsl_rng_uniform(rng.get()));
      int ix, iy, iz;
      index(x, ix, iy, iz);
      const std::vector<int> cx = neighbours(ix, nx), cy = neighbours(iy, ny);
      bool free = true;
      for (int kz = iz - 1; kz <= iz + 1 && free; ++kz)
        for (std::size_t b = 0; b < cy.size() && free; ++b)
          for (std::size_t a = 0; a < cx.size() && free; ++a) {
            auto it = grid.find(key(cx[a], cy[b], kz));
            if (it == grid.end()) continue;
            for (int j : it->second) {
              const double rs = r + c.radius[j];
              if (apart(c.centre[j], x).squaredNorm() < rs * rs) {
                free = false;
                break;
              }
            }
          }
      if (!free) continue;
      c.centre.push_back(x);
      grid[key(ix, iy, iz)].push_back(i);
      break;
    }
  }
  return c;
}

}  // namespace poresph::geom::dem
