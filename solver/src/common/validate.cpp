#include "common/validate.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "poresph/pair_aperture.hpp"

namespace poresph::detail {

namespace {
[[noreturn]] void fail(const std::string& message) { throw std::invalid_argument(message); }
}  // namespace

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void requireSameDiscretisation(const DiscretisationSettings& built, const DiscretisationSettings& asked) {
  auto differ = [](const char* what, const std::string& b, const std::string& a) {
    fail(std::string("settings ask for ") + what + " = " + a + " but the discretisation was built with " + b);
  };
  if (built.D_e != asked.D_e) differ("D_e", num(built.D_e), num(asked.D_e));
  if (built.h_factor != asked.h_factor) differ("h_factor", num(built.h_factor), num(asked.h_factor));
  if (built.threads != asked.threads) differ("threads", std::to_string(built.threads), std::to_string(asked.threads));
  if (built.general_path != asked.general_path)
    differ("general_path", built.general_path ? "true" : "false", asked.general_path ? "true" : "false");
  if (built.exclude_closed != asked.exclude_closed)
    differ("exclude_closed", built.exclude_closed ? "true" : "false", asked.exclude_closed ? "true" : "false");
  if (built.wrap != asked.wrap) differ("wrap", axesText(built.wrap), axesText(asked.wrap));
  if (built.mirror != asked.mirror) differ("mirror", axesText(built.mirror), axesText(asked.mirror));
}

std::string axesText(const std::array<bool, 3>& axes) {
  std::string t;
  for (int a = 0; a < 3; ++a)
    if (axes[std::size_t(a)]) t += "xyz"[a];
  return t.empty() ? "none" : t;
}

void requireWrappable(const ParticleSet& p, const std::array<bool, 3>& wrap, const std::array<bool, 3>& mirror) {
  for (int a = 0; a < 3; ++a) {
    const std::string axis(1, "xyz"[a]);
    if (mirror[std::size_t(a)]) {
      if (wrap[std::size_t(a)]) fail("axis " + axis + " cannot be both wrapped and mirrored");
      if (a >= p.dim) fail("cannot mirror axis " + axis + " of a " + std::to_string(p.dim) + "-D particle set");
      if (a == p.axis) fail("cannot mirror the gradient axis " + axis + ": its ends are the boundary layers");
      for (std::size_t i = 0; i < p.size(); ++i)
        if (!(p.position[i][a] >= p.lo[a] && p.position[i][a] <= p.hi[a]))
          fail("particle " + std::to_string(i) + " lies outside the box along the mirrored axis " + axis);
    }
    if (!wrap[std::size_t(a)]) continue;
    if (a >= p.dim) fail("cannot wrap axis " + axis + " of a " + std::to_string(p.dim) + "-D particle set");
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (a == p.axis && p.kind[i] != Kind::Fluid)
        fail("cannot wrap the gradient axis " + axis + " of a set with boundary particles (particle " +
             std::to_string(i) + ")");
      const double x = p.position[i][a];
      if (!(x >= p.lo[a] && x <= p.hi[a]))
        fail("particle " + std::to_string(i) + " lies outside the box along the wrapped axis " + axis + " (" +
             num(x) + " not in [" + num(p.lo[a]) + ", " + num(p.hi[a]) + "])");
    }
  }
}

void requireMeaningful(const DiscretisationSettings& s) {
  requirePositive(s.D_e, "D_e");
  requirePositive(s.h_factor, "h_factor");
  if (s.D_e < 1e-16 || s.D_e > 1e-3)
    fail("D_e = " + num(s.D_e) + " m^2/s is outside the accepted range 1e-16 to 1e-3 m^2/s (solids to gases)");
  if (s.h_factor > 4.0) fail("h_factor = " + num(s.h_factor) + " is outside the accepted range (0, 4]");
}

void requirePositive(double value, const char* what) {
  if (!std::isfinite(value) || value <= 0.0) fail(std::string(what) + " = " + num(value) + " must be finite and > 0");
}

void validateParticles(const ParticleSet& p) {
  if (p.dim != 2 && p.dim != 3) fail("particle set dim = " + std::to_string(p.dim) + " must be 2 or 3");
  if (p.axis < 0 || p.axis >= p.dim)
    fail("particle set axis = " + std::to_string(p.axis) + " must be in 0.." + std::to_string(p.dim - 1));
  requirePositive(p.dx, "particle set dx");
  for (int a = 0; a < p.dim; ++a)
    if (!std::isfinite(p.lo[a]) || !std::isfinite(p.hi[a]) || !(p.hi[a] > p.lo[a]))
      fail("particle set box: hi[" + std::to_string(a) + "] = " + num(p.hi[a]) + " must exceed lo[" +
           std::to_string(a) + "] = " + num(p.lo[a]));
  const std::size_t n = p.position.size();
  if (n == 0) fail("particle set is empty");
  if (p.volume.size() != n || p.diffusivity.size() != n || p.kind.size() != n)
    fail("particle set: position, volume, diffusivity and kind must have the same length (" + std::to_string(n) +
         ", " + std::to_string(p.volume.size()) + ", " + std::to_string(p.diffusivity.size()) + ", " +
         std::to_string(p.kind.size()) + ")");
  if (!p.aperture.empty() && p.aperture.size() != n * std::size_t(apertureSlots(p.dim)))
    fail("particle set: " + std::to_string(p.aperture.size()) + " pair apertures for " + std::to_string(n) +
         " particles, expected " + std::to_string(apertureSlots(p.dim)) + " each");
  for (float c : p.aperture)
    if (!(c >= 0.0f && c <= 1.0f)) fail("particle set: pair aperture " + num(c) + " is outside [0, 1]");
  std::size_t fluid = 0;
  for (std::size_t i = 0; i < n; ++i) {
    auto at = [i] { return " of particle " + std::to_string(i); };  // built only for a message
    const int k = int(p.kind[i]);
    if (k < 0 || k > 2) fail("kind" + at() + " = " + std::to_string(k) + " must be 0 (fluid), 1 (inlet) or 2 (outlet)");
    for (int a = 0; a < p.dim; ++a)
      if (!std::isfinite(p.position[i][a])) fail("position" + at() + " is not finite");
    if (!std::isfinite(p.volume[i]) || p.volume[i] <= 0.0) fail("volume" + at() + " = " + num(p.volume[i]) + " must be > 0");
    if (!std::isfinite(p.diffusivity[i]) || p.diffusivity[i] <= 0.0)
      fail("diffusivity" + at() + " = " + num(p.diffusivity[i]) + " must be finite and > 0");
    if (p.kind[i] == Kind::Fluid) ++fluid;
  }
  if (fluid == 0) fail("particle set has no fluid particle");
}

}  // namespace poresph::detail
