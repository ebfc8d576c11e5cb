#pragma once
/// \file units.hpp
/// Length values on the command line: "0.2mm", "200um", "2e-4m", or a bare number in metres.
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace poresph::cli {

/// Parses a length with an optional unit (m, cm, mm, um) into metres.
/// Throws std::invalid_argument naming `what` (the flag) when the text is not a finite length.
inline double parseLength(const std::string& text, const std::string& what) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double value = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(value))
    throw std::invalid_argument(what + ": '" + text + "' is not a length (examples: 0.2mm, 200um, 2e-4m)");
  const std::string unit(end);
  double scale = 0.0;
  if (unit.empty() || unit == "m") scale = 1.0;
  else if (unit == "cm") scale = 1e-2;
  else if (unit == "mm") scale = 1e-3;
  else if (unit == "um" || unit == "µm") scale = 1e-6;
  else
    throw std::invalid_argument(what + ": unknown unit '" + unit + "' in '" + text + "' (use m, cm, mm or um)");
  return value * scale;
}

/// CLI11 transformer-style helper: a validator that accepts any parseLength()-able text.
struct LengthValidator {
  std::string operator()(const std::string& text) const {
    try {
      parseLength(text, "length");
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return {};
  }
};

}  // namespace poresph::cli
