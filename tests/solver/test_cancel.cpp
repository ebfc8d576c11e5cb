// Cancelling a run through its settings' cancel flag (discretisation.hpp): the transient stops
// between batches of steps, the steady and tensor solves between CG iterations, each with
// Cancelled; a flag left unset changes no result; a run cancelled from another thread stops
// within a batch of its start.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>

#include "lattice_column.hpp"
#include "poresph/steady.hpp"
#include "poresph/tensor.hpp"
#include "poresph/transient.hpp"

namespace {

using poresph::test::latticeColumn;
constexpr double kDx = 1e-4;

bool speckle(int i, int j, int k) { return (unsigned(i * 73856093) ^ unsigned(j * 19349663) ^ unsigned(k * 83492791)) % 5u < 2u; }

TEST(Cancel, ASetFlagStopsEverySolverWithCancelled) {
  const poresph::ParticleSet column = latticeColumn(3, {12, 12, 20}, kDx, 2, speckle);
  std::atomic<bool> cancel{true};
  poresph::TransientSettings ts;
  ts.output_tv = {0.05, 0.1};
  ts.cancel = &cancel;
  EXPECT_THROW(poresph::runTransient(column, ts), poresph::Cancelled);
  poresph::SteadySettings ss;
  ss.cancel = &cancel;
  try {
    poresph::solveSteady(column, ss);
    ADD_FAILURE() << "the steady solve ran to its end";
  } catch (const poresph::Cancelled& e) {
    EXPECT_NE(std::string(e.what()).find("cancelled at iteration 1"), std::string::npos) << e.what();
  }
  poresph::TensorSettings tt;
  tt.cancel = &cancel;
  const poresph::ParticleSet cell = latticeColumn(3, {10, 12, 14}, kDx, 2, speckle, {}, 0);
  EXPECT_THROW(poresph::solveTensor(cell, tt), poresph::Cancelled);
  // Unset, the flag changes nothing.
  cancel = false;
  poresph::SteadySettings plain;
  EXPECT_EQ(poresph::solveSteady(column, ss).tau, poresph::solveSteady(column, plain).tau);
}

TEST(Cancel, ARunCancelledFromAnotherThreadStopsSoon) {
  // Heun on this column to T_v = 0.6 takes about 7 x 10^4 steps of 4 x 10^4 open particles, tens
  // of seconds on one thread; the flag is set after 0.2 s.
  const poresph::ParticleSet column = latticeColumn(3, {40, 40, 120}, kDx, 2, speckle);
  std::atomic<bool> cancel{false};
  poresph::TransientSettings ts;
  ts.output_tv = {0.2, 0.4, 0.6};
  ts.threads = 1;
  ts.cancel = &cancel;
  std::thread setter([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    cancel = true;
  });
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW(poresph::runTransient(column, ts), poresph::Cancelled);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  setter.join();
  EXPECT_GE(seconds, 0.2);
  EXPECT_LT(seconds, 2.0) << "a batch is sized to about 0.1 s";
}

}  // namespace
