#pragma once
// Internal: settings validation, diameter sampling and the initial loose cloud of packSpheres.
#include <vector>

#include "dem_engine.hpp"
#include "poresph/geom/sphere_pack.hpp"

namespace poresph::geom::dem {

// The most spheres packSpheres accepts: at ~0.06 s of CPU per sphere (docs/DEM.md) a million
// take about 17 h; more is refused before any work instead of running for days.
inline constexpr int kMaxSpheres = 1000000;

// Throws std::invalid_argument naming the first bad setting.
void validate(const PackSettings& s);

// Porosity of random close packing of spheres with these diameters (Desmond & Weeks, PRE 90,
// 022204, 2014: phi_rcp = 0.634 + 0.0658 delta + 0.0857 S delta^1.5, delta and S the polydispersity
// and skewness of the diameters). Friction lowered to zero under the plate packs no denser, and
// walls only loosen a bed, so a target below it cannot be reached.
double closePackingPorosity(const std::vector<double>& radius);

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
