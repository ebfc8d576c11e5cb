#pragma once
// main() of a gtest program run under mpirun: one PETSc session for every test, one rank prints,
// and the exit status fails on every rank if a test failed on any.
//
//   poresph::petsc::Session* session = nullptr;   // what the tests ask for the rank and size
//   int main(int argc, char** argv) { return poresph::test::runTestsOnEveryRank(argc, argv, session); }
//   expectRefusedAlike<std::invalid_argument>([&] { solve(file); }, "h <= dx");   // alike on every rank
#include <gtest/gtest.h>
#include <petscsys.h>

#include <string>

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

// Throws E on every rank with the same one-line message, containing `part`.
template <class E, class Fn>
void expectRefusedAlike(Fn&& fn, const std::string& part) {
  std::string what;
  try {
    fn();
    ADD_FAILURE() << "not refused: " << part;
  } catch (const E& e) {
    what = e.what();
  }
  EXPECT_NE(what.find(part), std::string::npos) << what;
  EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  int len = int(what.size()), all = 0;
  MPI_Allreduce(&len, &all, 1, MPI_INT, MPI_MAX, PETSC_COMM_WORLD);
  EXPECT_EQ(len, all) << "the same message on every rank: " << what;
}

}  // namespace poresph::test
