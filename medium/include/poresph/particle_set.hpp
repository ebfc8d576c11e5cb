#pragma once
/// \file particle_set.hpp
/// The SPH particle set: what the solver consumes, whoever made it (mkmedium, a micro-CT image, ...).
///
/// Geometry convention (METHOD.md section 4): the column is the box [lo, hi]; along the gradient
/// axis it spans 0 <= x <= L, so lo[axis] = 0 and hi[axis] = L. Fluid particles lie inside it,
/// inlet boundary particles below x = 0, outlet boundary particles above x = L.
///
/// \code
///   poresph::ParticleSet set;
///   set.dim = 2; set.axis = 1; set.dx = 1e-4;
///   set.lo = {0, 0, 0}; set.hi = {1.2e-2, 1.2e-2, 0};
///   set.add({0.5e-4, 0.5e-4, 0}, 1e-8, 1.0, poresph::Kind::Fluid);
/// \endcode
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace poresph {

/// Role of a particle. The values are those stored in the medium file's `kind` attribute.
enum class Kind : std::int32_t { Fluid = 0, Inlet = 1, Outlet = 2 };

using Vec3 = std::array<double, 3>;

struct ParticleSet {
  int dim = 3;      ///< 2 or 3; in 2-D the third coordinate is ignored (keep it 0)
  int axis = 2;     ///< gradient axis: 0 = x, 1 = y, 2 = z
  double dx = 0.0;  ///< lattice spacing [m]; sets h = h_factor * dx and the profile's slice width
  Vec3 lo{0, 0, 0}; ///< column box, lower corner [m] (lo[axis] = 0)
  Vec3 hi{0, 0, 0}; ///< column box, upper corner [m] (hi[axis] = L)
  /// Axes along which the medium's geometry is periodic with period hi[a] - lo[a]: its shapes wrap
  /// across those faces (mkmedium --periodic). What a solver wraps is its own setting; a file
  /// periodic along the gradient axis still carries boundary layers beyond both ends.
  std::array<bool, 3> periodic{false, false, false};

  std::vector<Vec3> position;      ///< [m]
  std::vector<double> volume;      ///< [m^dim]
  std::vector<double> diffusivity; ///< relative to the free-solution D_e (1 = free water)
  std::vector<Kind> kind;
  /// Empty, or sub-voxel pair apertures (pair_aperture.hpp): apertureSlots(dim) per particle.
  std::vector<float> aperture;

  std::size_t size() const { return position.size(); }
  /// A set with this one's frame (dim, axis, dx, box, periodic axes) and no particles.
  ParticleSet frame() const {
    ParticleSet f;
    f.dim = dim;
    f.axis = axis;
    f.dx = dx;
    f.lo = lo;
    f.hi = hi;
    f.periodic = periodic;
    return f;
  }
  double length() const { return hi[axis] - lo[axis]; }
  /// Column volume (area in 2-D): the denominator of porosity.
  double columnVolume() const {
    double v = 1.0;
    for (int a = 0; a < dim; ++a) v *= hi[a] - lo[a];
    return v;
  }
  void add(const Vec3& x, double v, double d, Kind k) {
    position.push_back(x);
    volume.push_back(v);
    diffusivity.push_back(d);
    kind.push_back(k);
  }
  void reserve(std::size_t n) {
    position.reserve(n);
    volume.reserve(n);
    diffusivity.reserve(n);
    kind.reserve(n);
  }
};

}  // namespace poresph
