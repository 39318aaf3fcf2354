// Newmark-beta time integration in effective-stiffness form (MPS-FEM paper, sec. 2.2).
// Linear systems factorise Kbar = K + a0 M + a1 C once per dt and reuse it; nonlinear
// systems run Newton iterations on the dynamic residual inside every step, with the
// deformational damping g(y, v) of corotational bodies (StructuralSystem) in it.
// With an added-mass stabilisation M_a (StructuralSystem::added_mass) every step solves
// (M + M_a) a_n+1 + C v_n+1 + f_int(y_n+1) = F_n+1 + M_a a_n: M + M_a replaces M in Kbar
// and in the history force, and M_a a_n (a_n the last computed acceleration) joins the load.
#pragma once

#include <Eigen/Dense>
#include <utility>

#include "mpsfem/structure/sparse_cholesky.hpp"
#include "mpsfem/structure/system.hpp"

namespace mpsfem::structure {

struct NewmarkParameters {
  double beta = 0.25;  // 1/4, 1/2: average acceleration, unconditionally stable, no numerical damping
  double gamma = 0.5;
};

struct NewmarkCoefficients {
  NewmarkCoefficients(const NewmarkParameters& p, double dt);
  double a0, a1, a2, a3, a4, a5, a6, a7;
};

// Newton stops when ||R||_2 <= tolerance * max(||F||_2, ||f_int||_2, ||M a + C v + g||_2), R the
// residual of the step's equation of motion (or when all of them are zero), or when the
// last correction is below tolerance * ||y||_2: at tiny amplitudes the round-off of the
// axial force, EA * eps, can exceed tolerance times the load, and Newton stagnates there.
struct NewtonSettings {
  double tolerance = 1e-8;
  int max_iterations = 30;

  bool converged(double relative_residual, double correction, double displacement) const {
    return relative_residual <= tolerance || correction <= tolerance * displacement;
  }
};

struct DynamicState {
  Eigen::VectorXd displacement, velocity, acceleration;
};

// Acceleration consistent with the equation of motion at the given y, v and force; with an
// added mass, of the stabilised one with a_-1 = 0 (at rest before the start):
// (M + M_a) a_0 = F - f_int(y) - C v.
DynamicState initial_state(const StructuralSystem& system, Eigen::VectorXd displacement, Eigen::VectorXd velocity,
                           const Eigen::VectorXd& force);

struct StepReport {
  int iterations = 0;     // Newton corrections (0 for a linear system)
  double residual = 0.0;  // final relative residual
};

class Newmark {
 public:
  Newmark(const StructuralSystem& system, double dt, DynamicState initial, NewmarkParameters parameters = {},
          NewtonSettings newton = {});

  // Advances one step; `force` is the external load at the end of the step. With an added mass the
  // step compensates with M_a `compensation` (default: the current acceleration a_n).
  StepReport step(const Eigen::VectorXd& force, const Eigen::VectorXd* compensation = nullptr);
  // Changes the step size (refactorises a linear system's Kbar).
  void set_dt(double dt);
  // Continues from an earlier state (a repeated coupling window returns to its start). The step
  // size and Kbar stay: they depend on dt alone, and Newton refactorises its tangent every iteration.
  void set_state(DynamicState state);

  // The deformational damping force g (StructuralSystem) in the equation of motion at the current
  // state: that of the last step (its rates over the step), or g at a state given by the
  // constructor or set_state (the rates B v). Empty without deformational damping.
  const Eigen::VectorXd& damping_force() const { return damping_force_; }

  // The end-of-step acceleration that the Newmark relations turn into the end-of-step `velocity`.
  Eigen::VectorXd acceleration_reaching(const Eigen::VectorXd& velocity) const {
    return (velocity - state_.velocity - coefficients_.a6 * state_.acceleration) / coefficients_.a7;
  }
  double dt() const { return dt_; }
  const DynamicState& state() const { return state_; }

 private:
  Eigen::VectorXd history_force(const NewmarkCoefficients& k) const;
  Eigen::VectorXd stabilised_load(const Eigen::VectorXd& force, const Eigen::VectorXd& compensation) const;  // F + M_a a_c
  void update_rates(const Eigen::VectorXd& displacement);
  StepReport step_newton(const Eigen::VectorXd& force);

  const StructuralSystem& system_;
  NewmarkParameters parameters_;
  NewtonSettings newton_;
  double dt_;
  NewmarkCoefficients coefficients_;
  SparseMatrix inertia_mass_;     // M + M_a (M without an added mass)
  SparseMatrix inertia_damping_;  // a0 (M + M_a) + a1 C
  SparseCholesky factor_;         // of Kbar (linear systems)
  DynamicState state_;
  Eigen::VectorXd damping_force_;
};

}  // namespace mpsfem::structure
