#pragma once
// Test helper: run a command line with stdout and stderr captured through files in `dir`, and
// read a file whole. For the suites that drive the built tools.
//
//   RunResult r = runTool(dir, SPHDIFF_EXE + std::string(" medium.vdb --quiet"));
//   EXPECT_EQ(r.status, 0) << r.err;
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace poresph::test {

struct RunResult {
  int status = -1;  ///< exit status, -1 when the command did not exit (a signal)
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `command` through the shell; the capture files in `dir` are removed afterwards.
inline RunResult runTool(const std::filesystem::path& dir, const std::string& command) {
  const std::string cmd =
      command + " > '" + (dir / "stdout.txt").string() + "' 2> '" + (dir / "stderr.txt").string() + "'";
  const int raw = std::system(cmd.c_str());
  RunResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(dir / "stdout.txt");
  r.err = slurp(dir / "stderr.txt");
  std::filesystem::remove(dir / "stdout.txt");
  std::filesystem::remove(dir / "stderr.txt");
  return r;
}

}  // namespace poresph::test
