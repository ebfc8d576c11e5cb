#pragma once
// main() of a gtest program run under mpirun: one PETSc session for every test, one rank prints,
// and the exit status fails on every rank if a test failed on any.
//
//   poresph::petsc::Session* session = nullptr;   // what the tests ask for the rank and size
//   int main(int argc, char** argv) { return poresph::test::runTestsOnEveryRank(argc, argv, session); }
#include <gtest/gtest.h>

#include "poresph/petsc_session.hpp"

namespace poresph::test {

inline int runTestsOnEveryRank(int argc, char** argv, poresph::petsc::Session*& session) {
  ::testing::InitGoogleTest(&argc, argv);
  poresph::petsc::Session s;
  session = &s;
  if (s.rank() != 0) {  // one rank prints; every rank's failures still fail its exit status
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int status = RUN_ALL_TESTS();
  const bool ok = s.allOk(status == 0);
  session = nullptr;
  return ok ? 0 : 1;
}

}  // namespace poresph::test
