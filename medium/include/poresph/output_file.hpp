#pragma once
/// \file output_file.hpp
/// What every writer of a result file shares: where a path really writes to, and temporary files
/// that do not outlive an interrupted run.
#include <string>

namespace poresph {

/// Where writing `path` lands. A symlink is followed to its target (so that the link stays a link
/// and the target is updated); `via_temp` is false when the target exists and is not a regular
/// file (/dev/null, a FIFO), which must be written directly: a rename would replace it.
struct OutputTarget {
  std::string path;
  bool via_temp = true;
};
OutputTarget resolveOutput(const std::string& path);

/// Writes `content` to `path` through `path`'s target's `.tmp.<pid>` and a rename (directly into a
/// device node or FIFO), so a failure never leaves a partial file; throws std::runtime_error.
void writeFileAtomically(const std::string& path, const std::string& content);

/// For programs (the tools' main), never called by the libraries: installs handlers for SIGINT,
/// SIGTERM and SIGHUP, where those are still at their default action, that unlink every
/// temporary file a TempFileGuard holds and re-raise the signal, so the process still ends as the
/// signal says. A host that does not call it (a Python interpreter) keeps its own signal handling;
/// a signal then leaves the in-flight temporary behind.
void removeTempFilesOnSignal();

/// Registers `path`, a temporary file being written, for removal by removeTempFilesOnSignal's
/// handlers if a signal arrives before release(). Up to 16 files at once; more are simply not
/// registered.
class TempFileGuard {
 public:
  explicit TempFileGuard(const std::string& path);
  ~TempFileGuard() { release(); }
  TempFileGuard(const TempFileGuard&) = delete;
  TempFileGuard& operator=(const TempFileGuard&) = delete;
  /// The file is no longer in flight (renamed or removed).
  void release();

 private:
  int slot_ = -1;
};

}  // namespace poresph
