#pragma once
/// \file runtime_tuning.hpp
/// Two settings of the C and OpenMP runtimes that make the tools faster, and that the runtimes
/// read only when a process starts, so a tool re-executes itself once to get them:
///
///   int main(int argc, char** argv) {
///     poresph::cli::tuneRuntime(argv);  // first, before any thread starts
///     ...
///
/// - GLIBC_TUNABLES=glibc.malloc.hugetlb=1, where the kernel gives transparent huge pages only to
///   memory that asks for them (THP mode "madvise", Debian's default): glibc's malloc then asks
///   for its large blocks. The 256^3 steady solve takes 16 to 17 s instead of 24 to 25 s, mostly
///   because its set-up page-faults 512 times less often.
/// - OMP_WAIT_POLICY=passive: the multigrid-CG paths open an OpenMP region per vector operation,
///   and libgomp's default spins at each region's end, which on a machine shared with other jobs
///   makes two threads far slower than one (BDF2 on the paper's column: 6.3 s instead of 3.1 s).
///   On a quiet machine the two policies measure the same.
/// Neither changes a result (docs/PERFORMANCE.md, Memory pages and Threads). A variable already
/// in the environment, even set to "", is left as it is; under valgrind, which would run the new
/// image uninstrumented, nothing is done.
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

/// OMP_WAIT_POLICY as this process has it ("" when unset: libgomp's default).
inline std::string ompWaitPolicy() {
  const char* p = std::getenv("OMP_WAIT_POLICY");
  return p ? p : "";
}

/// Re-executes the program with the settings above that its environment lacks. Returns,
/// changing nothing, when it lacks none, under valgrind, or when exec fails.
inline void tuneRuntime(char** argv) {
  const char* preload = std::getenv("LD_PRELOAD");
  if (preload && std::strstr(preload, "vgpreload")) return;
  const bool tunables = !std::getenv("GLIBC_TUNABLES") && transparentHugePageMode() == "madvise";
  const bool wait = !std::getenv("OMP_WAIT_POLICY");
  if (!tunables && !wait) return;
  if (tunables) setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 1);
  if (wait) setenv("OMP_WAIT_POLICY", "passive", 1);
  execv("/proc/self/exe", argv);
  if (tunables) unsetenv("GLIBC_TUNABLES");
  if (wait) unsetenv("OMP_WAIT_POLICY");
}

}  // namespace poresph::cli
