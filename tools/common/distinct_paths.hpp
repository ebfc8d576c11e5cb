#pragma once
/// \file distinct_paths.hpp
/// The tools' checks of their output paths, made before any work so that a bad path writes
/// nothing: checkWritable (the directory exists and is writable, the path is not a directory and
/// is valid UTF-8, as the JSON reports record it) and refuseClobbering (no output overwrites an
/// input or another output, after resolving ".", ".." and symbolic links). Both throw
/// std::invalid_argument naming the option.
///
///   poresph::cli::checkWritable(report, "--report");
///   poresph::cli::refuseClobbering({{medium, "medium"}}, {{report, "--report"}, {csv, "--csv-prefix"}});
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace poresph::cli {

/// Whether `s` is well-formed UTF-8 (no stray continuation byte, no truncated sequence).
inline bool validUtf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    const int n = c < 0x80 ? 0 : (c >> 5) == 6 ? 1 : (c >> 4) == 14 ? 2 : (c >> 3) == 30 ? 3 : -1;
    if (n < 0 || i + std::size_t(n) >= s.size() + (n == 0 ? 1 : 0)) return false;
    for (int k = 1; k <= n; ++k)
      if ((static_cast<unsigned char>(s[i + std::size_t(k)]) >> 6) != 2) return false;
    i += std::size_t(n) + 1;
  }
  return true;
}

/// The directory of `path` must exist and be writable, and `path` must not be a directory.
inline void checkWritable(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  if (path.empty()) throw std::invalid_argument(what + ": empty path");
  if (!validUtf8(path)) throw std::invalid_argument(what + ": the path is not valid UTF-8");
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw std::invalid_argument(what + ": directory '" + dir.string() + "' does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    throw std::invalid_argument(what + ": directory '" + dir.string() + "' is not writable");
  if (fs::is_directory(path, ec)) throw std::invalid_argument(what + ": '" + path + "' is a directory");
}

using NamedPaths = std::vector<std::pair<std::string, std::string>>;  // (path, the option that gave it)

inline void refuseClobbering(const NamedPaths& inputs, const NamedPaths& outputs) {
  namespace fs = std::filesystem;
  auto resolve = [](const std::string& p) {
    std::error_code ec;
    const fs::path r = fs::weakly_canonical(fs::absolute(p), ec);
    return ec ? fs::absolute(p).lexically_normal() : r;
  };
  std::vector<std::pair<fs::path, std::string>> seen;
  for (const auto& [path, what] : inputs) seen.emplace_back(resolve(path), what);
  for (const auto& [path, what] : outputs) {
    const fs::path r = resolve(path);
    for (const auto& [other, other_what] : seen)
      if (r == other)
        throw std::invalid_argument(what + " " + path + ": the same file as " + other_what +
                                    " (it would be overwritten); choose another path");
    seen.emplace_back(r, what);
  }
}

}  // namespace poresph::cli
