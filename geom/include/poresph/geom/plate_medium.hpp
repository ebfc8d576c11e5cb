#pragma once
/// \file plate_medium.hpp
/// Monte-Carlo media of oriented cuboid plates (METHOD.md section 2), a Boolean model: plates of
/// random size at uniformly random positions, overlaps allowed, clipped at the column faces,
/// all sharing one tilt. The gradient axis is z.
///
/// Orientation. `angle` A in [0, 90] deg is the tilt between the plate plane and the gradient
/// axis: the plate normal makes the angle 90 - A with z (A = 0: plates stand vertical, the
/// gradient runs along them; A = 90: plates lie horizontal). With strike direction
/// s = (cos az, sin az, 0) (az = `azimuth`), the normal is n = cos A (e_z x s) + sin A e_z and the
/// dip direction d = n x s; the plate's length axis is cos(spin) s + sin(spin) d and its width
/// axis n x length. Defaults: azimuth 0 (strike along x, so vertical plates face y), spin random
/// in [0, 180) deg, azimuth optionally random in [0, 360).
///
/// Centres. By default centres are uniform in the column dilated on every side by the
/// circumradius of the largest possible plate: only then is the Boolean model homogeneous up to
/// the column faces (a plate centred just outside still covers the face); with centres only in the
/// column the solid fraction drops near the faces. `CentreRegion::Column` gives the literal
/// reading "centres uniform in the column" (what the paper's ~720 plates suggest).
///
/// Periodic axes (`periodic`): plates wrap across those faces (voxelise.hpp) and their centres
/// are uniform in [0, P_a) there whatever `centres` says: with the wrap every position of the
/// period is equally covered, so no dilation is needed, and one would over-weight the faces.
///
/// Count. Plates are drawn one by one and voxelised incrementally; the first count at which the
/// column's (voxel) porosity reaches or passes the target stops the draw, and of the last two
/// counts the one closer to the target is kept, so the porosity is within one plate's worth.
/// Or `count` fixes the number drawn. Same seed, same medium (GSL mt19937).
///
/// \code
///   poresph::geom::PlateSettings s;
///   s.angle_deg = 45;
///   poresph::geom::PlateMedium m = poresph::geom::makePlateMedium(s);  // n ~ 0.45
/// \endcode
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "poresph/geom/shapes.hpp"
#include "poresph/geom/voxelise.hpp"
#include "poresph/medium_file.hpp"

namespace poresph::geom {

/// A closed interval [min, max] of lengths [m].
struct LengthRange {
  double min = 0.0, max = 0.0;
};

enum class CentreRegion { Dilated, Column };

struct PlateSettings {
  Vec3 size{12e-3, 12e-3, 17.5e-3};  ///< requested column extents [m]
  double dx = 0.2e-3;                ///< lattice spacing [m]
  double angle_deg = 0.0;            ///< tilt between plate plane and gradient axis, [0, 90]
  double azimuth_deg = 0.0;          ///< strike direction from x, used unless random_azimuth
  bool random_azimuth = false;
  double spin_deg = 0.0;             ///< in-plane rotation of the length axis from the strike, unless random_spin
  bool random_spin = true;
  LengthRange length{2.0e-3, 3.0e-3};
  LengthRange width{1.6e-3, 2.4e-3};
  LengthRange thickness{0.4e-3, 0.8e-3};
  double target_porosity = 0.45;     ///< used when count == 0
  long count = 0;                    ///< > 0: draw exactly this many plates
  long max_count = 200000;           ///< give up (porosity unreachable) after this many plates
  CentreRegion centres = CentreRegion::Dilated;  ///< along the non-periodic axes
  PeriodicAxes periodic{false, false, false};    ///< axes along which plates wrap
  std::uint64_t seed = 1;
};

struct PlateMedium {
  std::vector<Cuboid> plates;      ///< every plate kept, in draw order (some may miss the column)
  SolidMask mask;                  ///< the voxelised column
  std::size_t plates_in_column = 0;///< plates that made at least one site solid when added
  double porosity = 0.0;           ///< voxel porosity of the column
  std::string warning;             ///< non-empty when the thinnest plate is under 2 dx
};

/// Throws std::invalid_argument (one line naming the parameter) on: angle outside [0, 90],
/// target porosity outside (0, 1), a range with min <= 0 or min > max, dx <= 0 or too coarse for
/// the thinnest plate (under 1 dx), a bad size, count < 0, max_count < 1.
void validate(const PlateSettings& s);

/// The cuboid with the given centre, full dimensions and orientation (angles in degrees).
Cuboid orientedPlate(const Vec3& centre, double length, double width, double thickness, double angle_deg,
                     double azimuth_deg, double spin_deg);

/// Builds the medium. Throws std::invalid_argument as validate(), and when the target porosity is
/// unreachable (not reached within max_count plates, or so close to 1 that zero plates is closest).
PlateMedium makePlateMedium(const PlateSettings& s);

}  // namespace poresph::geom
