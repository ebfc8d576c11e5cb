#pragma once
// Internal: settings validation, diameter sampling and the initial loose cloud of packSpheres.
#include <vector>

#include "dem_engine.hpp"
#include "poresph/geom/sphere_pack.hpp"

namespace poresph::geom::dem {

// Throws std::invalid_argument naming the first bad setting.
void validate(const PackSettings& s);

// Expected sphere volume <pi d^3 / 6> of the diameter distribution [m^3].
double meanSphereVolume(const PackSettings& s);

// Non-overlapping spheres at rest, uniformly random (random sequential addition, largest first)
// in x in [r, box_x - r], y in [r, box_y - r] (with periodic sides [0, box_x), [0, box_y), no
// overlap through the nearest image), z in [r, height - r], height sized for the settings'
// cloud_fraction and grown by 10 % whenever a sphere finds no room.
struct Cloud {
  std::vector<V3> centre;
  std::vector<double> radius;
  double height = 0;  // top of the cloud region [m]
};
Cloud makeCloud(const PackSettings& s);

}  // namespace poresph::geom::dem
