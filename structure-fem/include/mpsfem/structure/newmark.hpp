// Newmark-beta time integration in effective-stiffness form (MPS-FEM paper, sec. 2.2).
// Linear systems factorise Kbar = K + a0 M + a1 C once per dt and reuse it; nonlinear
// systems run Newton iterations on the dynamic residual inside every step.
#pragma once

#include <Eigen/Dense>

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

// Newton stops when ||R||_2 <= tolerance * max(||F||_2, ||f_int||_2, ||M a + C v||_2), R the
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

// Acceleration consistent with the equation of motion at the given y, v and force.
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

  // Advances one step; `force` is the external load at the end of the step.
  StepReport step(const Eigen::VectorXd& force);
  // Changes the step size (refactorises a linear system's Kbar).
  void set_dt(double dt);

  double dt() const { return dt_; }
  const DynamicState& state() const { return state_; }

 private:
  Eigen::VectorXd history_force(const NewmarkCoefficients& k) const;
  void update_rates(const Eigen::VectorXd& displacement);
  StepReport step_newton(const Eigen::VectorXd& force);

  const StructuralSystem& system_;
  NewmarkParameters parameters_;
  NewtonSettings newton_;
  double dt_;
  NewmarkCoefficients coefficients_;
  SparseMatrix inertia_damping_;  // a0 M + a1 C
  SparseCholesky factor_;         // of Kbar (linear systems)
  DynamicState state_;
};

}  // namespace mpsfem::structure
