// Heun on the general sparse operator (the A form, dC/dt = A C): two fused row sweeps per step, rows split statically over
// the threads (each row's sum has a fixed order, so the thread count cannot change the result);
// one thread team runs a whole batch of steps.
#include <stdexcept>

#include <Eigen/SparseCore>
#include <omp.h>

#include "common/parallel.hpp"
#include "common/team_barrier.hpp"
#include "discretisation/general_operator.hpp"
#include "time/stepper.hpp"

namespace poresph::detail {

namespace {
class SparseStepper final : public Stepper {
 public:
  SparseStepper(const GeneralOperator& op, const std::vector<double>& c)
      : op_(op), threads_(threadsFor(op.size(), op.threads())), b_(op.heldSource(c)), c_(op.scatter(c)) {
    if (std::size_t(op.A().rows()) != op.size()) throw std::logic_error("Heun on an operator without its explicit form");
    ct_.setZero(long(op.size()));
  }

  void advance(long steps, double dt, double dt_last) override {
    const RowMatrix& A = op_.A();
    const long n = A.rows();
    const double* b = b_.data();
    const int* outer = A.outerIndexPtr();
    const int* inner = A.innerIndexPtr();
    const double* value = A.valuePtr();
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

  void gather(std::vector<double>& out) const override { op_.gather(c_, out); }
  std::size_t interactions() const override { return op_.interactions(); }

 private:
  const GeneralOperator& op_;
  int threads_;
  Eigen::VectorXd b_, c_, ct_;
};
}  // namespace

std::unique_ptr<Stepper> makeSparseStepper(const Discretisation& d, const std::vector<double>& c) {
  const auto* op = dynamic_cast<const GeneralOperator*>(&d.op());
  if (!op) throw std::logic_error("makeSparseStepper: the discretisation is a lattice one (set general_path)");
  return std::make_unique<SparseStepper>(*op, c);
}

std::unique_ptr<Stepper> makeHeunStepper(const Discretisation& d, const std::vector<double>& c,
                                         bool single_precision) {
  if (!d.onLattice()) return makeSparseStepper(d, c);
  const DiscretisationSettings& s = d.settings();
  if (!(s.wrap[2] || s.mirror[2]) || d.particles().dim == 2) return makeLatticeStepper(d, c, single_precision);
  if (single_precision) throw std::invalid_argument("single-precision Heun is not available with z wrapped or mirrored");
  return makeOperatorHeunStepper(d, c);
}

}  // namespace poresph::detail
