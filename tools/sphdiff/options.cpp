// Parsers of sphdiff's list and range flags (see options.hpp).
#include "options.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace poresph::sphdiff {
namespace {

double parseNumber(const std::string& item, const std::string& flag, const std::string& whole) {
  const char* begin = item.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (item.empty() || end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    throw std::invalid_argument(flag + ": '" + item + "' in '" + whole + "' is not a number");
  return v;
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, sep)) parts.push_back(part);
  if (!text.empty() && text.back() == sep) parts.emplace_back();
  return parts;
}

}  // namespace

std::vector<double> parseList(const std::string& text, const std::string& flag) {
  std::vector<double> v;
  for (const std::string& item : split(text, ',')) v.push_back(parseNumber(item, flag, text));
  if (v.empty()) throw std::invalid_argument(flag + ": empty list");
  return v;
}

std::vector<double> parseRange(const std::string& text, const std::string& flag) {
  const auto parts = split(text, ':');
  if (parts.size() != 3) throw std::invalid_argument(flag + ": '" + text + "' is not START:STOP:STEP");
  try {
    return tvRange(parseNumber(parts[0], flag, text), parseNumber(parts[1], flag, text),
                   parseNumber(parts[2], flag, text));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(flag + ": " + e.what());
  }
}

std::vector<double> mergeSnapshots(std::vector<double>& output_tv, const std::vector<double>& snapshot_tv) {
  auto same = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)); };
  std::vector<double> snaps;
  for (double s : snapshot_tv) {
    auto it = std::find_if(output_tv.begin(), output_tv.end(), [&](double o) { return same(o, s); });
    if (it == output_tv.end()) {
      // Inserted in order, without sorting the rest: an out-of-order --tv list stays refusable.
      output_tv.insert(std::upper_bound(output_tv.begin(), output_tv.end(), s), s);
      snaps.push_back(s);
    } else {
      snaps.push_back(*it);
    }
  }
  std::sort(snaps.begin(), snaps.end());
  snaps.erase(std::unique(snaps.begin(), snaps.end()), snaps.end());
  return snaps;
}

}  // namespace poresph::sphdiff
