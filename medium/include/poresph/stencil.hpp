#pragma once
/// \file stencil.hpp
/// Which lattice sites interact: the one definition behind mkmedium's flood fill and every lattice
/// path of the solver. Two sites of the dx lattice interact when 0 < r < 2h (METHOD.md section 2),
/// with pairs at exactly r = 2h (where the kernel's gradient vanishes) left out despite rounding.
///
/// \code
///   for (const poresph::StencilOffset& o : poresph::interactionStencil(3, 1.0))  // h = dx: 26 offsets
///     use(o.d[0], o.d[1], o.d[2], o.r2);                                      // r2 = 1, 2 or 3
/// \endcode
#include <array>
#include <cmath>
#include <vector>

namespace poresph {

/// Pairs closer than 2h (1 - kSupportTolerance) interact. The margin keeps lattice pairs at exactly
/// r = 2h (where dW/dr = 0) out of the interaction graph despite rounding in r.
inline constexpr double kSupportTolerance = 1e-9;

/// One neighbour offset in lattice units and its squared length |d|^2 (1 face, 2 edge, 3 corner
/// at h = dx).
struct StencilOffset {
  std::array<int, 3> d{0, 0, 0};
  int r2 = 0;
};

/// Every offset d != 0 with |d| dx < 2h (1 - kSupportTolerance), h = h_factor dx, in the order z, y, x
/// (x fastest); d[2] = 0 in 2-D.
inline std::vector<StencilOffset> interactionStencil(int dim, double h_factor) {
  const double reach = 2.0 * h_factor * (1.0 - kSupportTolerance);
  const int span = int(std::ceil(2.0 * h_factor));
  const int cz = dim == 3 ? span : 0;
  std::vector<StencilOffset> out;
  for (int c = -cz; c <= cz; ++c)
    for (int b = -span; b <= span; ++b)
      for (int a = -span; a <= span; ++a) {
        const int r2 = a * a + b * b + c * c;
        if (r2 > 0 && double(r2) < reach * reach) out.push_back({{a, b, c}, r2});
      }
  return out;
}

}  // namespace poresph
