// Random damage of a valid medium: readMedium either reads it or refuses it with one bounded line;
// it never aborts, crashes, hangs or leaves a file behind. Each case runs in a child process so that
// a crash is reported as the case that caused it instead of ending the suite. The damage is seeded,
// but the file it damages is not the same bytes from run to run (OpenVDB writes a fresh UUID), so
// each run tries a slightly different set of cases.
#include "poresph/medium_file.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <set>
#include <thread>

namespace fs = std::filesystem;
using namespace poresph;

namespace {

// Beyond the path it names: the reader cuts what follows to 240 characters, plus ": damaged: "
// and "...". (A fixed total would depend on where the build tree lives.)
constexpr std::size_t kMaxAfterPath = 260;

// A 6x5x8 column with a few solid sites and three boundary layers at each end; with varying D it
// is stored as a point list (every attribute kind present), without as a lattice medium's fluid
// mask, so damage can hit every grid, attribute and metadata kind of the schema.
Medium fuzzMedium(bool varyD) {
  Medium m;
  ParticleSet& p = m.particles;
  p.dx = 1e-4;
  p.hi = {6 * p.dx, 5 * p.dx, 8 * p.dx};
  m.solid.dims = {6, 5, 8};
  m.solid.dx = p.dx;
  m.solid.solid.assign(m.solid.sites(), 0);
  for (int s : {7, 31, 77, 150, 201}) m.solid.solid[s] = 1;
  for (int k = -3; k < 11; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 6; ++i) {
        if (k >= 0 && k < 8 && m.solid.solid[m.solid.index(i, j, k)]) continue;
        const Kind kind = k < 0 ? Kind::Inlet : k >= 8 ? Kind::Outlet : Kind::Fluid;
        p.add({(i + 0.5) * p.dx, (j + 0.5) * p.dx, (k + 0.5) * p.dx}, 1e-12, varyD && kind == Kind::Fluid && i < 2 ? 0.5 : 1.0, kind);
      }
  m.info.porosity = 235.0 / 240.0;
  m.info.porosity_open = m.info.porosity;
  m.info.generator = "fuzz";
  m.info.generator_version = "0";
  m.info.generator_params = R"({"seed":1})";
  return m;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeAll(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), std::streamsize(bytes.size()));
}

// The damages: byte flips, truncations and huge values written over the int32 length field that
// precedes each string OpenVDB stores (metadata names, type names, grid names).
std::vector<std::string> damages(const std::string& good, unsigned seed, int count) {
  std::mt19937 rng(seed);
  auto below = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  std::vector<std::size_t> lengthFields;
  for (const char* name : {"generator_params", "lattice_dims", "porosity", "solid", "fluid", "particles", "kind", "bool",
                           "ptdataidx32_ptdataidx32", "vec3i", "string"})
    for (std::size_t at = good.find(name); at != std::string::npos; at = good.find(name, at + 1))
      if (at >= 4) lengthFields.push_back(at - 4);
  std::vector<std::string> out;
  for (int c = 0; c < count; ++c) {
    std::string bad = good;
    const int type = c % 10;
    if (type < 6) {  // 1-4 bytes set to random values at random offsets
      const int n = 1 + int(below(4));
      for (int i = 0; i < n; ++i) bad[below(bad.size())] = char(below(256));
    } else if (type < 8) {  // truncation
      bad.resize(below(bad.size()));
    } else {  // a length field claims far more than the file holds
      const std::uint32_t huge = type == 8 ? 0x7ffffff0u : 0x10000000u + std::uint32_t(below(1u << 20));
      std::memcpy(&bad[lengthFields[below(lengthFields.size())]], &huge, 4);
    }
    out.push_back(std::move(bad));
  }
  return out;
}

// What the child found: 0 read, 1 refused with a good message, 2 refused with a bad message,
// 3 another exception type.
int readInChild(const std::string& path) {
  try {
    readMedium(path);
    return 0;
  } catch (const MediumError& e) {
    const std::string msg = e.what();
    bool printable = true;
    for (unsigned char ch : msg) printable = printable && ch >= 0x20 && ch < 0x7f;
    if (msg.size() <= path.size() + kMaxAfterPath && printable && msg.rfind(path, 0) == 0) return 1;
    std::fprintf(stderr, "bad message (%zu chars): %.400s\n", msg.size(), msg.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not a MediumError: %.300s\n", e.what());
    return 3;
  }
}

}  // namespace

TEST(MediumFuzz, RandomDamageIsReadOrRefusedInOneBoundedLine) {
  const fs::path dir = fs::path(PORESPH_TEST_TMPDIR) / "fuzz";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string goodPath = (dir / "good.vdb").string();
  std::vector<std::string> cases;
  for (bool varyD : {true, false}) {
    writeMedium(goodPath, fuzzMedium(varyD));
    const std::string good = readAll(goodPath);
    fs::remove(goodPath);
    ASSERT_GT(good.size(), 1000u);
    ASSERT_EQ(good.find("fluid") == std::string::npos, varyD) << "the lattice medium is stored as its fluid mask";
    for (std::string& bad : damages(good, varyD ? 12 : 13, 150)) cases.push_back(std::move(bad));
  }

  const std::string path = (dir / "damaged.vdb").string();
  int read = 0, refused = 0;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    writeAll(path, cases[c]);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) ::_exit(readInChild(path));
    int status = 0;
    // The reader's own bounds for a file this small: 3 CPU seconds, 22 s of wall time. A busy
    // damaged case may use its CPU seconds, which take longer than that on a loaded machine, so
    // only a read past the wall bound (and a margin) is a hang.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (::waitpid(pid, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > deadline) {
        ::kill(pid, SIGKILL);
        ::waitpid(pid, &status, 0);
        FAIL() << "case " << c << " hangs (over 30 s)";
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ASSERT_FALSE(WIFSIGNALED(status)) << "case " << c << " died of signal " << WTERMSIG(status);
    ASSERT_TRUE(WIFEXITED(status));
    const int code = WEXITSTATUS(status);
    ASSERT_TRUE(code == 0 || code == 1) << "case " << c << ": child result " << code;
    (code == 0 ? read : refused)++;
    std::set<std::string> left;
    for (const auto& e : fs::directory_iterator(dir)) left.insert(e.path().filename().string());
    ASSERT_EQ(left, std::set<std::string>{"damaged.vdb"}) << "case " << c << " left a file behind";
  }
  EXPECT_GT(refused, 100) << "the damage should mostly be refused (read " << read << ")";
  fs::remove_all(dir);
}
