// Output targets (symlinks followed, device nodes written through) and temporary files removed
// when a signal ends the writer.
#include "poresph/output_file.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "poresph/medium_file.hpp"

namespace fs = std::filesystem;
using namespace poresph;

namespace {

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(PORESPH_TEST_TMPDIR) / ("output_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Runs `body` in a child that then raises SIGTERM; returns the child's wait status.
template <typename Body>
int inChildThenSigterm(Body body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    removeTempFilesOnSignal();  // as the tools' main does
    body();
    ::raise(SIGTERM);
    ::_exit(0);  // not reached when the signal ends the process, as it must
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

}  // namespace

TEST(OutputFile, SignalRemovesRegisteredTempFileAndStillEndsTheProcess) {
  const fs::path dir = freshDir("signal");
  const fs::path temp = dir / "report.json.tmp.1";
  const int status = inChildThenSigterm([&] {
    std::ofstream(temp) << "half";
    static TempFileGuard guard(temp.string());  // still registered when the signal comes
  });
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  EXPECT_FALSE(fs::exists(temp));
}

TEST(OutputFile, ReleasedTempFileIsNotTouchedBySignal) {
  const fs::path dir = freshDir("released");
  const fs::path kept = dir / "renamed.json";
  const int status = inChildThenSigterm([&] {
    std::ofstream(kept) << "done";
    TempFileGuard guard(kept.string());
    guard.release();
  });
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_TRUE(fs::exists(kept));
}

TEST(OutputFile, SymlinkIsFollowedAndDeviceIsWrittenThrough) {
  const fs::path dir = freshDir("resolve");
  std::ofstream(dir / "target.json") << "old";
  fs::create_symlink(dir / "target.json", dir / "link.json");
  const OutputTarget viaLink = resolveOutput((dir / "link.json").string());
  EXPECT_EQ(fs::path(viaLink.path), fs::canonical(dir / "target.json"));
  EXPECT_TRUE(viaLink.via_temp);
  EXPECT_FALSE(resolveOutput("/dev/null").via_temp);
  EXPECT_TRUE(resolveOutput((dir / "new.json").string()).via_temp);
}

TEST(OutputFile, MediumWrittenThroughSymlinkAndToDevNull) {
  const fs::path dir = freshDir("medium");
  Medium m;
  ParticleSet& p = m.particles;
  p.dim = 2;
  p.axis = 1;
  p.dx = 1e-4;
  p.hi = {3e-4, 2e-4, 0};
  m.solid.dims = {3, 2, 1};
  m.solid.dx = p.dx;
  m.solid.solid.assign(6, 0);
  for (int j = -3; j < 5; ++j)
    for (int i = 0; i < 3; ++i)
      p.add({(i + 0.5) * 1e-4, (j + 0.5) * 1e-4, 0}, 1e-8, 1.0, j < 0 ? Kind::Inlet : j >= 2 ? Kind::Outlet : Kind::Fluid);
  m.info.porosity = m.info.porosity_open = 1.0;
  m.info.generator_params = "{}";
  fs::create_symlink("real.vdb", dir / "link.vdb");  // a relative, dangling link: its target is made
  writeMedium((dir / "link.vdb").string(), m);
  EXPECT_TRUE(fs::is_symlink(dir / "link.vdb"));
  EXPECT_EQ(readMedium((dir / "real.vdb").string()).particles.size(), p.size());
  writeMedium("/dev/null", m);
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_TRUE(e.path().filename() == "link.vdb" || e.path().filename() == "real.vdb") << e.path();
}

TEST(OutputFile, LibraryWritesInstallNoSignalHandler) {
  const fs::path dir = freshDir("no_handler");
  writeFileAtomically((dir / "a.json").string(), "{}");
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction now {};
    ASSERT_EQ(::sigaction(sig, nullptr, &now), 0);
    EXPECT_EQ(now.sa_handler, SIG_DFL) << "signal " << sig;
  }
}
