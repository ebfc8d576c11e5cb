#pragma once
/// \file huge_pages.hpp
/// Transparent huge pages for the command-line tools' large arrays.
///
/// Where the kernel gives transparent huge pages only to memory that asks for them (THP mode
/// "madvise", Debian's default), glibc's malloc asks for them only when the tunable
/// glibc.malloc.hugetlb is set, and it reads tunables once, when the process starts. So a tool
/// that wants them re-executes itself once with the tunable set:
///
///   int main(int argc, char** argv) {
///     poresph::cli::preferHugePages(argv);  // first, before any thread starts
///     ...
///
/// The results do not change; the 256^3 steady solve takes 16 to 17 s instead of 24 to 25 s,
/// mostly because its set-up page-faults 512 times less often (docs/PERFORMANCE.md, Memory pages).
/// Setting GLIBC_TUNABLES yourself (even to "") keeps the process as it is.
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

namespace poresph::cli {

/// The kernel's THP mode: "always", "madvise", "never", or "" where there is no THP.
inline std::string transparentHugePageMode() {
  std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
  const std::string modes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto open = modes.find('['), close = modes.find(']');
  return open == std::string::npos || close < open ? "" : modes.substr(open + 1, close - open - 1);
}

/// Whether large malloc blocks of this process get huge pages.
inline bool hugePagesInUse() {
  const std::string mode = transparentHugePageMode();
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  return mode == "always" || (mode == "madvise" && tunables && std::strstr(tunables, "glibc.malloc.hugetlb=1"));
}

/// Re-executes the program with GLIBC_TUNABLES=glibc.malloc.hugetlb=1 when that would give it
/// huge pages: THP mode "madvise", GLIBC_TUNABLES unset, and not under valgrind (which would run
/// the new image uninstrumented). Returns, changing nothing, when any of these fails or exec does.
inline void preferHugePages(char** argv) {
  if (std::getenv("GLIBC_TUNABLES")) return;
  const char* preload = std::getenv("LD_PRELOAD");
  if (preload && std::strstr(preload, "vgpreload")) return;
  if (transparentHugePageMode() != "madvise") return;
  setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 1);
  execv("/proc/self/exe", argv);
  unsetenv("GLIBC_TUNABLES");
}

}  // namespace poresph::cli
