// Output targets and the signal-safe registry of in-flight temporary files.
#include "poresph/output_file.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <climits>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <mutex>

namespace poresph {

namespace fs = std::filesystem;

OutputTarget resolveOutput(const std::string& path) {
  OutputTarget t{path, true};
  std::error_code ec;
  fs::path p(path);
  // Link by link (bounded like the kernel's ELOOP), so that a dangling link gives its would-be
  // target, which the write then creates.
  for (int hops = 0; hops < 40 && fs::is_symlink(fs::symlink_status(p, ec)); ++hops) {
    const fs::path next = fs::read_symlink(p, ec);
    if (ec) break;
    p = (next.is_absolute() ? next : p.parent_path() / next).lexically_normal();
  }
  t.path = p.string();
  const fs::file_status st = fs::status(t.path, ec);
  if (fs::exists(st) && !fs::is_regular_file(st)) t.via_temp = false;
  return t;
}

namespace {

constexpr int kSlots = 16;
// Fixed storage only: the handler may read it at any instant, so nothing here allocates or locks.
char g_paths[kSlots][PATH_MAX];
std::atomic<bool> g_used[kSlots];
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs lock-free flags");

constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

extern "C" void removeTempFilesAndReraise(int sig) {
  for (int i = 0; i < kSlots; ++i)
    if (g_used[i].load(std::memory_order_acquire)) ::unlink(g_paths[i]);
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

std::mutex g_claim;  // between threads registering at once; the handler never takes it

}  // namespace

void removeTempFilesOnSignal() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int sig : kSignals) {
      struct sigaction old {};
      if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler != SIG_DFL) continue;  // the program's own choice
      struct sigaction sa {};
      sa.sa_handler = removeTempFilesAndReraise;
      sigemptyset(&sa.sa_mask);
      for (int other : kSignals) sigaddset(&sa.sa_mask, other);
      ::sigaction(sig, &sa, nullptr);
    }
  });
}

TempFileGuard::TempFileGuard(const std::string& path) {
  if (path.size() >= PATH_MAX) return;
  std::lock_guard<std::mutex> lock(g_claim);
  for (int i = 0; i < kSlots; ++i) {
    if (g_used[i].load(std::memory_order_relaxed)) continue;
    std::memcpy(g_paths[i], path.c_str(), path.size() + 1);
    g_used[i].store(true, std::memory_order_release);  // the path is complete before the handler can see it
    slot_ = i;
    return;
  }
}

void TempFileGuard::release() {
  if (slot_ < 0) return;
  std::lock_guard<std::mutex> lock(g_claim);
  g_used[slot_].store(false, std::memory_order_release);
  slot_ = -1;
}

void writeFileAtomically(const std::string& path, const std::string& content) {
  const OutputTarget target = resolveOutput(path);
  if (!target.via_temp) {  // /dev/null or a FIFO: a rename would replace the node, so write through it
    std::ofstream out(target.path, std::ios::binary);
    out << content;
    out.close();
    if (!out) throw std::runtime_error("cannot write '" + path + "'");
    return;
  }
  const std::string tmp = target.path + ".tmp." + std::to_string(getpid());
  TempFileGuard guard(tmp);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << content;
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error("cannot write '" + path + "'");
    }
  }
  std::error_code ec;
  fs::rename(tmp, target.path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write '" + path + "': " + ec.message());
  }
}

}  // namespace poresph
