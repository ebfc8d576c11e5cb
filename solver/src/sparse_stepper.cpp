// Heun on the general sparse operator: two fused row sweeps per step, rows split statically over
// the threads (each row's sum has a fixed order, so the thread count cannot change the result).
#include <Eigen/SparseCore>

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

  void step(double dt) override {
    const long n = sys_.A.rows();
    const int* outer = sys_.A.outerIndexPtr();
    const int* inner = sys_.A.innerIndexPtr();
    const double* value = sys_.A.valuePtr();
    const double* b = sys_.b.data();
    double* c = c_.data();
    double* ct = ct_.data();
#pragma omp parallel num_threads(threads_)
    {
#pragma omp for schedule(static)
      for (long i = 0; i < n; ++i) {
        double f = b[i];
        for (int k = outer[i]; k < outer[i + 1]; ++k) f += value[k] * c[inner[k]];
        ct[i] = c[i] + dt * f;
      }
#pragma omp for schedule(static)
      for (long i = 0; i < n; ++i) {
        double f = b[i];
        for (int k = outer[i]; k < outer[i + 1]; ++k) f += value[k] * ct[inner[k]];
        c[i] = 0.5 * (c[i] + ct[i] + dt * f);
      }
    }
  }

  void gather(std::vector<double>& out) const override {
    for (std::size_t r = 0; r < sys_.particle.size(); ++r) out[sys_.particle[r]] = c_[long(r)];
  }

  std::size_t interactions() const override { return sys_.interactions; }

 private:
  SphSystem sys_;
  int threads_;
  Eigen::VectorXd c_, ct_;
};
}  // namespace

std::unique_ptr<Stepper> makeSparseStepper(const StepperInput& in) { return std::make_unique<SparseStepper>(in); }

}  // namespace poresph::detail
