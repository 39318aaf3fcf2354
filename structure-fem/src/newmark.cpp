#include "mpsfem/structure/newmark.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <limits>
#include <stdexcept>

namespace mpsfem::structure {

namespace {

bool same_pattern(const SparseMatrix& a, const SparseMatrix& b) {
  return a.isCompressed() && b.isCompressed() && a.rows() == b.rows() && a.cols() == b.cols() &&
         a.nonZeros() == b.nonZeros() &&
         std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.outerSize() + 1, b.outerIndexPtr()) &&
         std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), b.innerIndexPtr());
}

// K_t + (a0 M + a1 C): the assembled matrices of a beam model share one pattern, and then
// this is a sum of value arrays (the same sums as the general sparse sum).
SparseMatrix effective_tangent(SparseMatrix tangent, const SparseMatrix& inertia_damping) {
  if (!same_pattern(tangent, inertia_damping)) return SparseMatrix(tangent + inertia_damping);
  tangent.coeffs() += inertia_damping.coeffs();
  return tangent;
}

// M + M_a, or M itself (the same values) without an added mass.
SparseMatrix inertia_mass(const StructuralSystem& system) {
  return system.has_added_mass() ? SparseMatrix(system.mass() + system.added_mass()) : system.mass();
}

}  // namespace

NewmarkCoefficients::NewmarkCoefficients(const NewmarkParameters& p, double dt)
    : a0(1.0 / (p.beta * dt * dt)),
      a1(p.gamma / (p.beta * dt)),
      a2(1.0 / (p.beta * dt)),
      a3(1.0 / (2.0 * p.beta) - 1.0),
      a4(p.gamma / p.beta - 1.0),
      a5(dt / 2.0 * (p.gamma / p.beta - 2.0)),
      a6(dt * (1.0 - p.gamma)),
      a7(p.gamma * dt) {}

DynamicState initial_state(const StructuralSystem& system, Eigen::VectorXd displacement, Eigen::VectorXd velocity,
                           const Eigen::VectorXd& force) {
  SparseCholesky mass;
  mass.factorize(inertia_mass(system));
  Eigen::VectorXd unbalanced =
      force - system.internal_force(displacement, false).force - system.damping() * velocity;
  if (system.has_deformational_damping()) unbalanced -= system.deformational_damping_at(displacement, velocity);
  Eigen::VectorXd acceleration = mass.solve(unbalanced);
  return {std::move(displacement), std::move(velocity), std::move(acceleration)};
}

Newmark::Newmark(const StructuralSystem& system, double dt, DynamicState initial, NewmarkParameters parameters,
                 NewtonSettings newton)
    : system_(system), parameters_(parameters), newton_(newton), dt_(dt), coefficients_(parameters, dt),
      inertia_mass_(inertia_mass(system)), state_(std::move(initial)) {
  if (!(parameters.beta > 0.0) || !(parameters.gamma > 0.0))
    throw std::invalid_argument("Newmark beta and gamma must be positive");
  set_dt(dt);
  if (system_.has_deformational_damping())
    damping_force_ = system_.deformational_damping_at(state_.displacement, state_.velocity);
}

void Newmark::set_state(DynamicState state) {
  state_ = std::move(state);
  if (system_.has_deformational_damping())
    damping_force_ = system_.deformational_damping_at(state_.displacement, state_.velocity);
}

void Newmark::set_dt(double dt) {
  if (!(dt > 0.0)) throw std::invalid_argument("Newmark: dt must be positive");
  dt_ = dt;
  coefficients_ = NewmarkCoefficients(parameters_, dt);
  inertia_damping_ = coefficients_.a0 * inertia_mass_ + coefficients_.a1 * system_.damping();
  if (!system_.nonlinear()) factor_.factorize(SparseMatrix(system_.stiffness() + inertia_damping_));
}

// (M + M_a) (a0 y + a2 v + a3 a) + C (a1 y + a4 v + a5 a): the part of Fbar carried over from step t.
Eigen::VectorXd Newmark::history_force(const NewmarkCoefficients& k) const {
  const DynamicState& s = state_;
  return inertia_mass_ * (k.a0 * s.displacement + k.a2 * s.velocity + k.a3 * s.acceleration) +
         system_.damping() * (k.a1 * s.displacement + k.a4 * s.velocity + k.a5 * s.acceleration);
}

void Newmark::update_rates(const Eigen::VectorXd& displacement) {
  const NewmarkCoefficients& k = coefficients_;
  const Eigen::VectorXd acceleration = k.a0 * (displacement - state_.displacement) - k.a2 * state_.velocity -
                                       k.a3 * state_.acceleration;
  state_.velocity += k.a6 * state_.acceleration + k.a7 * acceleration;
  state_.acceleration = acceleration;
  state_.displacement = displacement;
}

StepReport Newmark::step(const Eigen::VectorXd& force, const Eigen::VectorXd* compensation) {
  if (force.size() != system_.size())
    throw std::invalid_argument(fmt::format("Newmark: force has {} entries, system {}", force.size(), system_.size()));
  if (!system_.has_added_mass()) {
    if (system_.nonlinear()) return step_newton(force);
    update_rates(factor_.solve(force + history_force(coefficients_)));
    return {};
  }
  const Eigen::VectorXd load = stabilised_load(force, compensation ? *compensation : state_.acceleration);
  if (system_.nonlinear()) return step_newton(load);
  update_rates(factor_.solve(load + history_force(coefficients_)));
  return {};
}

Eigen::VectorXd Newmark::stabilised_load(const Eigen::VectorXd& force, const Eigen::VectorXd& compensation) const {
  return force + system_.added_mass() * compensation;
}

StepReport Newmark::step_newton(const Eigen::VectorXd& force) {
  // Unknown y; a(y), v(y) follow from the Newmark relations, so the residual
  // R(y) = F + history - (a0 M + a1 C) y - g(y) - f_int(y) has Jacobian -(K_t + a0 M + a1 C + dg/dy)
  // (M + M_a for M, and F + M_a a_n for F, with an added mass). g: the deformational damping of
  // corotational bodies, on the Newmark rates of the element deformations over this step,
  // a1 (e(y) - e_n) - a4 edot_n - a5 eddot_n (StructuralSystem::deformational_damping), which
  // vanish for a rigid increment: objective over the step, not only in the limit dt -> 0.
  const NewmarkCoefficients& k = coefficients_;
  const Eigen::VectorXd inertia_rhs = force + history_force(k);
  const bool deformational_damping = system_.has_deformational_damping();
  const Eigen::VectorXd offsets =
      deformational_damping ? system_.deformation_rate_offsets(state_.displacement, state_.velocity,
                                                               &state_.acceleration, k.a1, k.a4, k.a5)
                            : Eigen::VectorXd();
  Eigen::VectorXd y = state_.displacement;
  double correction = std::numeric_limits<double>::infinity();
  StepReport report;
  for (report.iterations = 0;; ++report.iterations) {
    const InternalForce internal = system_.internal_force(y, true);
    const Eigen::VectorXd inertia = inertia_damping_ * y;
    Eigen::VectorXd residual = inertia_rhs - inertia - internal.force;
    // inertia_rhs - force - inertia = -(M a + C v) at the current iterate (- g too, with one).
    double scale;
    SparseMatrix damping_tangent;
    if (deformational_damping) {
      const Eigen::VectorXd g = system_.deformational_damping(y, offsets, k.a1, &damping_tangent);
      residual -= g;
      scale = std::max({force.norm(), internal.force.norm(), (inertia_rhs - force - inertia - g).norm()});
    } else {
      scale = std::max({force.norm(), internal.force.norm(), (inertia_rhs - force - inertia).norm()});
    }
    report.residual = scale > 0.0 ? residual.norm() / scale : 0.0;
    if (newton_.converged(report.residual, correction, y.norm())) {
      update_rates(y);
      if (deformational_damping) damping_force_ = system_.deformational_damping(y, offsets, k.a1, nullptr);
      return report;
    }
    if (report.iterations == newton_.max_iterations) break;
    SparseMatrix tangent = effective_tangent(internal.tangent, inertia_damping_);
    if (deformational_damping) tangent = effective_tangent(std::move(tangent), damping_tangent);
    factor_.factorize(tangent);
    const Eigen::VectorXd delta = factor_.solve(residual);
    correction = delta.norm();
    y += delta;
  }
  throw std::runtime_error(fmt::format("Newmark: Newton did not converge in {} iterations (relative residual {:.3e})",
                                       newton_.max_iterations, report.residual));
}

}  // namespace mpsfem::structure
