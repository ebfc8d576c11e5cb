// bench image: the porous column of the steady mode as a segmented image, for timing the image
// path end to end (mkmedium --image, then sphdiff --steady-only; docs/PERFORMANCE.md).
#include <cstdio>
#include <string>

#include "bench_common.hpp"
#include "poresph/npy.hpp"
#include "poresph/output_file.hpp"

namespace bench {

/// Writes `out` (default image.npy): a sites^3 uint8 NumPy array, 1 = pore, Fortran order (x
/// fastest, shape (x, y, z)), the Boolean-model spheres of porousColumn at `porosity`, `seed`.
int runImage(const Args& a) {
  const int n = int(get(a, "sites", 512));
  const double porosity = get(a, "porosity", 0.45);
  const unsigned long seed = (unsigned long)get(a, "seed", 7);
  const auto it = a.find("out");
  const std::string out = it == a.end() ? "image.npy" : it->second;
  if (n < 1 || n > 4096) throw std::invalid_argument("sites = " + std::to_string(n) + ": give 1 to 4096");
  if (!(porosity > 0 && porosity < 1)) throw std::invalid_argument("porosity must be in (0, 1)");
  const auto t0 = Clock::now();
  std::vector<char> solid = porousMask(n, n, n, porosity, seed);
  std::size_t pore = 0;
  for (char& s : solid) pore += (s = char(s == 0));  // in place: 1 = pore
  std::string bytes = poresph::npyHeader("|u1", {n, n, n}, true);
  bytes.append(solid.data(), solid.size());
  poresph::writeFileAtomically(out, bytes);
  std::printf("image %s: %d^3 sites, porosity %.4f (%zu pore voxels), seed %lu, Boolean-model spheres of radius "
              "2.5-6.25 sites; written in %.1f s\n",
              out.c_str(), n, double(pore) / double(solid.size()), pore, seed, seconds(t0));
  return 0;
}

}  // namespace bench
