// Heun over the Operator interface, for the lattice operator of a 3-D set with z wrapped (M = I):
// the wavefront stencil of heun_lattice.cpp walks z plane by plane and wraps x and y only.
//   C~ = C + dt (b - K C),   C(t + dt) = (C + C~ + dt (b - K C~)) / 2,
// each a single apply() (a = 1, s = -dt, base b scaled by dt); one thread team runs a batch.
#include <stdexcept>

#include "discretisation/lattice_operator.hpp"
#include "time/stepper.hpp"

namespace poresph::detail {

namespace {
class OperatorHeunStepper final : public Stepper {
 public:
  OperatorHeunStepper(const LatticeOperator& op, const std::vector<double>& c)
      : op_(op), b_(op.heldSource(c)), c_(op.scatter(c)) {
    ct_.setZero(c_.size());
    next_.setZero(c_.size());
  }

  void advance(long steps, double dt, double dt_last) override {
    Team(op_.threads()).run([&](const Member& m) {
      const auto [i0, i1] = m.range(0, op_.size());
      for (long k = 0; k < steps; ++k) {
        const double h = k + 1 < steps ? dt : dt_last;
        op_.apply(m, c_, ct_, 1.0, -h, h, 1.0, &b_);
        op_.apply(m, ct_, next_, 1.0, -h, h, 1.0, &b_);
        for (std::size_t i = i0; i < i1; ++i) c_[long(i)] = 0.5 * (c_[long(i)] + next_[long(i)]);
        m.sync();
      }
    });
  }

  void gather(std::vector<double>& out) const override { op_.gather(c_, out); }
  std::size_t interactions() const override { return op_.interactions(); }

 private:
  const LatticeOperator& op_;
  Eigen::VectorXd b_, c_, ct_, next_;
};
}  // namespace

std::unique_ptr<Stepper> makeOperatorHeunStepper(const Discretisation& d, const std::vector<double>& c) {
  const auto* op = dynamic_cast<const LatticeOperator*>(&d.op());
  if (!op) throw std::logic_error("makeOperatorHeunStepper: the discretisation is not a lattice one");
  return std::make_unique<OperatorHeunStepper>(*op, c);
}

}  // namespace poresph::detail
