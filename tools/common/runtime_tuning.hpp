#pragma once
/// \file runtime_tuning.hpp
/// A setting of the C runtime that makes the tools faster, and that glibc reads only when a
/// process starts, so a tool re-executes itself once to get it:
///
///   int main(int argc, char** argv) {
///     poresph::cli::tuneRuntime(argv);  // first, before any thread starts
///     ...
///
/// - GLIBC_TUNABLES=glibc.malloc.hugetlb=1, where the kernel gives transparent huge pages only to
///   memory that asks for them (THP mode "madvise", Debian's default): glibc's malloc then asks
///   for its large blocks. The 256^3 steady solve takes 16 to 17 s instead of 24 to 25 s, mostly
///   because its set-up page-faults 512 times less often.
/// It changes no result (docs/PERFORMANCE.md, Memory pages). A variable already in the
/// environment, even set to "", is left as it is; under valgrind, which would run the new image
/// uninstrumented, nothing is done. (OpenMP's wait policy needs no such care: the solver runs one
/// parallel region per solve or batch of steps, and its own barrier sleeps when waiting does not
/// pay; docs/PERFORMANCE.md, Threads.)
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

/// Re-executes the program with the tunable above when its environment lacks it. Returns,
/// changing nothing, when it has it, under valgrind, or when exec fails.
inline void tuneRuntime(char** argv) {
  const char* preload = std::getenv("LD_PRELOAD");
  if (preload && std::strstr(preload, "vgpreload")) return;
  if (std::getenv("GLIBC_TUNABLES") || transparentHugePageMode() != "madvise") return;
  setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 1);
  execv("/proc/self/exe", argv);
  unsetenv("GLIBC_TUNABLES");
}

}  // namespace poresph::cli
