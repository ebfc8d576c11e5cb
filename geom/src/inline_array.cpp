// In-line arrays of circles and spheres; see inline_array.hpp.
#include "poresph/geom/inline_array.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace poresph::geom {
namespace {
constexpr double kPi = 3.14159265358979323846;

void checkDim(int dim) {
  if (dim != 2 && dim != 3) throw std::invalid_argument("dim: must be 2 or 3, got " + std::to_string(dim));
}
}  // namespace

std::vector<Sphere> inlineArray(const InlineSettings& s) {
  checkDim(s.dim);
  if (!(s.radius > 0.0)) throw std::invalid_argument("radius: must be a positive length");
  if (!(s.pitch > 0.0)) throw std::invalid_argument("pitch: must be a positive length");
  int lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (int a = 0; a < s.dim; ++a) {
    if (!(s.size[a] > 0.0)) throw std::invalid_argument("size: every column extent must be a positive length");
    if (s.periodic[a]) {
      // Cells m whose centre (m + 1/2) p lies in [0, L): the wrap supplies the rest.
      lo[a] = 0;
      hi[a] = int(std::ceil(s.size[a] / s.pitch - 0.5)) - 1;
    } else {
      // Cells m whose body (centre (m + 1/2) p, radius r) overlaps [0, L].
      lo[a] = int(std::floor(-s.radius / s.pitch - 0.5)) + 1;
      hi[a] = int(std::ceil((s.size[a] + s.radius) / s.pitch - 0.5)) - 1;
    }
    if (hi[a] - lo[a] > 100000) throw std::invalid_argument("pitch: more than 100000 bodies along one axis");
  }
  std::vector<Sphere> bodies;
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) {
        Sphere b;
        b.radius = s.radius;
        b.centre = {(i + 0.5) * s.pitch, (j + 0.5) * s.pitch, s.dim == 3 ? (k + 0.5) * s.pitch : 0.0};
        bodies.push_back(b);
      }
  return bodies;
}

double inlinePorosity(int dim, double radius, double pitch) {
  checkDim(dim);
  const double q = radius / pitch;
  return dim == 2 ? 1.0 - kPi * q * q : 1.0 - 4.0 / 3.0 * kPi * q * q * q;
}

double squareArrayTortuosity(double n) {
  if (!(n > 0.0 && n <= 1.0)) throw std::invalid_argument("porosity: must lie in (0, 1]");
  const double f = 1.0 - n, f4 = f * f * f * f, f8 = f4 * f4;
  const double sigma = 1.0 - 2.0 * f / (1.0 + f - 0.305828 * f4 / (1.0 - 1.402960 * f8) - 0.013362 * f8);
  return n / sigma;
}

double inlineRadiusForPorosity(int dim, double pitch, double n) {
  checkDim(dim);
  if (!(n > 0.0 && n < 1.0)) throw std::invalid_argument("porosity: must lie in (0, 1)");
  if (!(pitch > 0.0)) throw std::invalid_argument("pitch: must be a positive length");
  const double n_touch = inlinePorosity(dim, 0.5 * pitch, pitch);
  if (n < n_touch) {
    std::ostringstream m;
    m << "porosity: " << n << " is unreachable for an in-line array in " << dim
      << "-D: the bodies touch at n = " << n_touch << "; ask for a porosity of at least that";
    throw std::invalid_argument(m.str());
  }
  const double f = 1.0 - n;
  return dim == 2 ? pitch * std::sqrt(f / kPi) : pitch * std::cbrt(3.0 * f / (4.0 * kPi));
}

}  // namespace poresph::geom
