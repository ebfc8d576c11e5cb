// Heun on the general sparse operator: two fused row sweeps per step, rows split statically over
// the threads (each row's sum has a fixed order, so the thread count cannot change the result);
// one thread team runs a whole batch of steps.
#include <Eigen/SparseCore>
#include <omp.h>

#include "team_barrier.hpp"

#include "sph_operator.hpp"
#include "stepper.hpp"

namespace poresph::detail {

namespace {
class SparseStepper final : public Stepper {
 public:
  explicit SparseStepper(const StepperInput& in)
      : sys_(buildSphSystem(*in.particles, *in.dynamic, *in.c, in.D_e, in.h, in.threads)),
        threads_(threadsFor(sys_.particle.size(), in.threads)) {
    c_.resize(sys_.A.rows());
    for (std::size_t r = 0; r < sys_.particle.size(); ++r) c_[long(r)] = (*in.c)[sys_.particle[r]];
    ct_.setZero(sys_.A.rows());
  }

  void advance(long steps, double dt, double dt_last) override {
    const long n = sys_.A.rows();
    const int* outer = sys_.A.outerIndexPtr();
    const int* inner = sys_.A.innerIndexPtr();
    const double* value = sys_.A.valuePtr();
    const double* b = sys_.b.data();
    double* c = c_.data();
    double* ct = ct_.data();
    TeamBarrier barrier;
#pragma omp parallel num_threads(threads_)
    {
#pragma omp single
      barrier.reset(omp_get_num_threads());
      const int nt = omp_get_num_threads(), id = omp_get_thread_num();
      const long i0 = n * id / nt, i1 = n * (id + 1) / nt;
      for (long k = 0; k < steps; ++k) {
        const double h = k + 1 < steps ? dt : dt_last;
        for (long i = i0; i < i1; ++i) {
          double f = b[i];
          for (int j = outer[i]; j < outer[i + 1]; ++j) f += value[j] * c[inner[j]];
          ct[i] = c[i] + h * f;
        }
        barrier.wait();
        for (long i = i0; i < i1; ++i) {
          double f = b[i];
          for (int j = outer[i]; j < outer[i + 1]; ++j) f += value[j] * ct[inner[j]];
          c[i] = 0.5 * (c[i] + ct[i] + h * f);
        }
        barrier.wait();
      }
    }
  }

  void gather(std::vector<double>& out) const override {
    for (std::size_t r = 0; r < sys_.particle.size(); ++r) out[sys_.particle[r]] = c_[long(r)];
  }

  std::size_t interactions() const override { return sys_.interactions; }
  bool onLattice() const override { return false; }

 private:
  SphSystem sys_;
  int threads_;
  Eigen::VectorXd c_, ct_;
};
}  // namespace

std::unique_ptr<Stepper> makeSparseStepper(const StepperInput& in) { return std::make_unique<SparseStepper>(in); }

}  // namespace poresph::detail
