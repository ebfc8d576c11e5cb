// The memory check shared by mkmedium's lattices and the image readers.
#include "poresph/geom/memory_budget.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace poresph::geom {

double availableMemoryBytes() {
  std::ifstream f("/proc/meminfo");
  std::string key;
  double kb = 0.0;
  while (f >> key >> kb) {
    if (key == "MemAvailable:") return kb * 1024.0;
    f.ignore(256, '\n');
  }
  return 0.0;
}

void refuseBeyondMemory(const std::string& what, double sites) {
  const double need = kBuildBytesPerSite * sites, have = availableMemoryBytes();
  if (have <= 0.0 || need <= have) return;
  char buf[256];
  std::snprintf(buf, sizeof buf, ": %.3g voxels need at least %.3g GB to become a medium (%.0f B a voxel), more than the %.3g GB free",
                sites, need / 1e9, kBuildBytesPerSite, have / 1e9);
  throw std::invalid_argument(what + buf);
}

}  // namespace poresph::geom
