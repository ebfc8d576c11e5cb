#pragma once
// The periodic images of a body that a column (or its neighbourhood) can meet: along each
// periodic axis a < dim every shift of the body by a whole number of periods P_a = dims[a] dx
// whose bounding box (centre +- ext) reaches within `margin` of the column [origin, origin + P].
// Along other axes only the body itself. Used by the voxeliser (margin 0) and the sub-voxel cut
// cells (whose pair boxes reach half a cell past a face).
//
//   forEachImage(mask, 3, c.centre, ext, periodic, 0.0, [&](const Vec3& centre) { ...; return 1; });
#include <cmath>
#include <cstddef>

#include "poresph/geom/voxelise.hpp"

namespace poresph::geom::detail {

/// Calls at(centre) for each image's centre and returns the sum of what it returns.
template <class At>
std::size_t forEachImage(const SolidMask& m, int dim, const Vec3& centre, const Vec3& ext, const PeriodicAxes& periodic,
                         double margin, At&& at) {
  int first[3] = {0, 0, 0}, last[3] = {0, 0, 0};
  double period[3] = {0, 0, 0};
  for (int a = 0; a < dim; ++a) {
    if (!periodic[a]) continue;
    period[a] = m.dims[a] * m.dx;
    first[a] = int(std::ceil((m.origin[a] - margin - centre[a] - ext[a]) / period[a]));
    last[a] = int(std::floor((m.origin[a] + period[a] + margin - centre[a] + ext[a]) / period[a]));
  }
  std::size_t sum = 0;
  for (int n2 = first[2]; n2 <= last[2]; ++n2)
    for (int n1 = first[1]; n1 <= last[1]; ++n1)
      for (int n0 = first[0]; n0 <= last[0]; ++n0)
        sum += at(Vec3{centre[0] + n0 * period[0], centre[1] + n1 * period[1], centre[2] + n2 * period[2]});
  return sum;
}

/// Half-extents of a cuboid's axis-aligned bounding box.
inline Vec3 boundingHalfExtents(const Cuboid& c) {
  Vec3 ext{0, 0, 0};
  for (int e = 0; e < 3; ++e)
    for (int a = 0; a < 3; ++a) ext[e] += c.half[a] * std::abs(c.axis[a][e]);
  return ext;
}

}  // namespace poresph::geom::detail
