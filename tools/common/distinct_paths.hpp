#pragma once
/// \file distinct_paths.hpp
/// The tools' one check that a run never overwrites what it reads nor writes one file twice:
/// every output path must name a file distinct from every input and every other output, after
/// resolving ".", ".." and symbolic links. Throws std::invalid_argument naming both options.
///
///   poresph::cli::refuseClobbering({{medium, "medium"}}, {{report, "--report"}, {csv, "--csv-prefix"}});
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace poresph::cli {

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
