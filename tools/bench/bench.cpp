// bench: speed of the SPH diffusion operator and of full transient runs (docs/PERFORMANCE.md).
//
//   bench ops particles=1e5 path=lattice|general|implicit threads=2 steps=200 float=0|1 factor=50
//       builds a 3-D porous lattice column (random overlapping spheres, n ~ 0.45) with about
//       `particles` open fluid particles, times `steps` Heun steps (2 operator evaluations each)
//       and prints particle-neighbour interactions per second and seconds per 1,000 steps;
//       path=implicit times `steps` BDF2 steps of `factor` x Heun's dt instead (after the
//       backward-Euler start) and prints CG iterations per step (general=1: the assembled
//       operator instead of the matrix-free lattice one; tol= CG's relative residual).
//   bench steady sites=100 threads=2 general=0|1 tol=1e-10
//       solveSteady on a porous sites^3 column (n ~ 0.45), timed (general=1: the assembled path).
//   bench tensor sites=0 threads=2 general=0|1 tol=1e-10
//       solveTensor (three periodic cell problems) on the paper's column (sites=N: an N^3 one),
//       timed, with peak memory per fluid particle.
//   bench image sites=512 porosity=0.45 seed=7 out=image.npy
//       writes the steady mode's porous column as a segmented sites^3 uint8 image (1 = pore,
//       Fortran order), the input of `mkmedium --image out --pore-value 1 --dx 2e-4`.
//   bench stream threads=2 mb=256
//       memory bandwidth ceiling: a STREAM-style triad a = b + s c over three arrays of `mb` MB each.
//   bench paper threads=2 path=lattice tv=0.2 float=0|1 runs=1 lateral=walls|periodic
//       the paper's 3-D column: 60 x 60 x 88 sites of 0.2 mm, n ~ 0.45, h = dx, beta = 0.125,
//       a full runTransient to T_v = 0.2 (12,391 Heun steps: 88 sites make L = 17.6 mm), `runs`
//       times, with the wall times' minimum, median and maximum (lateral=periodic: the lateral
//       faces wrapped, which on the lattice runs Heun on the operator's sweep).
//   bench implicit threads=1 integrator=bdf2|cn factors=10,50,200 | spt=50,100,200 tol=1e-6 heun=1 tv=0.2
//                  sites=0 general=0|1
//       the paper's column (sites=N: the N^3 column of the steady mode; general=1: the assembled
//       operator) with the implicit integrator at each dt = factor x Heun's step (or each
//       number of steps per unit T_v): steps,
//       CG iterations, wall and CPU time, fitted tau and its difference from Heun's (heun=1 runs
//       the Heun reference on the lattice path first).
// Every run also prints its peak resident memory per open particle.
#include <cstdio>
#include <exception>
#include <string>

#include "bench_common.hpp"
#include "runtime_tuning.hpp"

using namespace bench;

int main(int argc, char** argv) {
  poresph::cli::tuneRuntime(argv);
  const std::string wait = poresph::cli::ompWaitPolicy();
  std::printf("bench: malloc huge pages %s, OpenMP wait policy %s\n", poresph::cli::hugePagesInUse() ? "on" : "off",
              wait.empty() ? "libgomp's default" : wait.c_str());
  try {
    const std::string mode = argc > 1 ? argv[1] : "";
    const auto args = parseArgs(argc, argv, 2);
    if (mode == "ops") return runOps(args);
    if (mode == "paper") return runPaper(args);
    if (mode == "stream") return runStream(args);
    if (mode == "steady") return runSteady(args);
    if (mode == "implicit") return runImplicit(args);
    if (mode == "tensor") return runTensor(args);
    if (mode == "image") return runImage(args);
    std::fprintf(stderr, "usage: bench ops [particles=1e5] [path=lattice|general|implicit] [threads=2] [steps=200] [float=0|1]\n"
                         "                  [factor=50] [general=0|1] [tol=1e-6]\n"
                         "       bench implicit [threads=1] [integrator=bdf2|cn] [factors=10,50,200 | spt=50,100,200] [tol=1e-6]\n"
                         "                      [heun=1] [tv=0.2] [sites=0] [general=0|1]\n"
                         "       bench paper [threads=2] [path=lattice|general] [tv=0.2] [float=0|1] [runs=1] [lateral=walls|periodic]\n"
                         "       bench stream [threads=2] [mb=256]\n"
                         "       bench steady [sites=100] [threads=2] [general=0|1] [tol=1e-10]\n"
                         "       bench tensor [sites=0] [threads=2] [general=0|1] [tol=1e-10]\n"
                         "       bench image [sites=512] [porosity=0.45] [seed=7] [out=image.npy]\n"
                         "(see the comment at the top of tools/bench/bench.cpp)\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench: %s\n", e.what());
    return 1;
  }
}
