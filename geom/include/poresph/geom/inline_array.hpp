#pragma once
/// \file inline_array.hpp
/// In-line (square / simple cubic) arrays of circles (2-D) or spheres (3-D) for validation
/// against the classical conduction results (METHOD.md section 7). Body centres sit at the cell
/// centres ((m + 1/2) pitch) along every axis; bodies cut by a column face are kept and clipped
/// by voxelisation. Along `periodic` axes only the bodies centred in [0, size) are returned, to be
/// voxelised with the same axes wrapped (voxelise.hpp); when size is a whole number of pitches
/// this is the same mask as the clipped array, otherwise the wrapped one has a seam at the face
/// (two bodies closer, or further apart, than the pitch). The defaults are the paper's 2-D case (METHOD.md section 2): a 12 mm square,
/// 4 x 4 circles of radius 1.0 mm on a 3 mm pitch.
///
/// \code
///   poresph::geom::InlineSettings s;                       // the paper's 2-D case
///   std::vector<poresph::geom::Sphere> c = poresph::geom::inlineArray(s);   // 16 circles
///   double r = poresph::geom::inlineRadiusForPorosity(2, 3e-3, 0.649);      // ~1.0 mm
/// \endcode
#include <array>
#include <vector>

#include "poresph/geom/shapes.hpp"

namespace poresph::geom {

struct InlineSettings {
  int dim = 2;
  Vec3 size{12e-3, 12e-3, 0.0};  ///< column extents [m]; in 2-D size[2] is ignored
  double radius = 1.0e-3;        ///< [m]
  double pitch = 3.0e-3;         ///< centre-to-centre distance [m]
  std::array<bool, 3> periodic{false, false, false};  ///< axes the bodies will wrap along
};

/// The bodies of the array that reach into the column [0, size] (centred in it along periodic
/// axes). Throws std::invalid_argument
/// on dim not 2 or 3, a non-positive radius, pitch or size.
std::vector<Sphere> inlineArray(const InlineSettings& s);

/// Continuum porosity of an unbounded array: 1 - pi r^2 / p^2 (2-D), 1 - 4 pi r^3 / (3 p^3) (3-D).
double inlinePorosity(int dim, double radius, double pitch);

/// The exact tortuosity tau = n / sigma of the square array of insulating cylinders at continuum
/// porosity n (Perrins, McKenzie & McPhedran, Proc. R. Soc. A 369, 207, 1979: sigma = 1 - 2f /
/// (1 + f - 0.305828 f^4 / (1 - 1.402960 f^8) - 0.013362 f^8), f = 1 - n, accurate to 1e-6 for
/// f <= 0.5): the value the 2-D array between no-flux walls (its symmetry planes) converges to.
double squareArrayTortuosity(double n);

/// The radius that gives continuum porosity n. Throws std::invalid_argument when n is outside
/// (0, 1) or needs touching/overlapping bodies (2r > pitch: n < 1 - pi/4 in 2-D, 1 - pi/6 in 3-D),
/// where the array stops being the one the references describe.
double inlineRadiusForPorosity(int dim, double pitch, double n);

}  // namespace poresph::geom
