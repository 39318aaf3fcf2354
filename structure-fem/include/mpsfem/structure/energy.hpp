// Energy balance of a time integration: kinetic + strain + dissipated - external work
// - initial energy stays zero. Work and dissipation per step use the trapezoidal
// averages dy.(F_t + F_t+dt)/2 and dy.C(v_t + v_t+dt)/2, with which the balance is
// exact for a linear system under average-acceleration Newmark (beta 1/4, gamma 1/2);
// other parameters show their algorithmic dissipation in balance_error(). The deformational
// damping g of corotational bodies is booked as dy.(g_t + g_t+dt)/2 with the g of the steps'
// equations (Newmark::damping_force); at the first state, and after a resume, g at the state
// (its rates B v), so a resumed run's damping figure can differ from the uninterrupted run's in
// the last digits (its motion does not: the steps depend on the state alone).
// The account is of the physical structure: kinetic energy uses M alone, never the
// added-mass stabilisation M_a. Its net force on the structure, S_n = -M_a (a_n - a_n-1)
// (M a_n + C v_n + f_int = F_n + S_n; a_-1 = 0), is booked as `stabilisation` work, so
// the balance still closes; in a consistent coupled run S stands for the fluid's added
// inertia not yet in F (it is zero in a steady state).
#pragma once

#include <Eigen/Dense>

#include <stdexcept>

#include "mpsfem/structure/newmark.hpp"
#include "mpsfem/structure/system.hpp"

namespace mpsfem::structure {

struct Energies {
  double kinetic = 0.0;
  double strain = 0.0;
  double damping = 0.0;   // dissipated since t = 0
  double external = 0.0;  // work done by the loads since t = 0
  double stabilisation = 0.0;  // work done by the added-mass stabilisation force S since t = 0
};

class EnergyAccount {
 public:
  EnergyAccount(const StructuralSystem& system, const DynamicState& initial, const Eigen::VectorXd& initial_force);

  // Books the step from the previous state (the last one recorded) to `now` under `force` at its end.
  // With an added mass, `compensation` is the acceleration the step compensated with (default: the
  // previous state's), so S = -M_a (a_now - compensation). `damping_force`: the deformational
  // damping g in the step's equation at `now` (Newmark::damping_force(); default: g at the state).
  void record(const DynamicState& now, const Eigen::VectorXd& force, const Eigen::VectorXd* compensation = nullptr,
              const Eigen::VectorXd* damping_force = nullptr);

  // A resumed run: the account as it stood at the restart point, whose state and force the
  // constructor took; `stabilisation_force` is S there (zero without an added mass).
  void resume(const Energies& accumulated, double initial_energy, const Eigen::VectorXd& stabilisation_force);

  const Energies& energies() const { return energies_; }
  // S at the last recorded state (an empty vector without an added mass).
  const Eigen::VectorXd& stabilisation_force() const { return previous_stabilisation_; }
  double initial_energy() const { return initial_energy_; }
  // kinetic + strain + damping - external - stabilisation - initial: zero up to round-off when exact.
  double balance_error() const;

 private:
  void measure(const DynamicState& state);

  const StructuralSystem& system_;
  DynamicState previous_;
  Eigen::VectorXd previous_force_;
  Eigen::VectorXd previous_stabilisation_;  // S at the previous state (added mass only)
  Eigen::VectorXd previous_damping_;        // g at the previous state (deformational damping only)
  Energies energies_;
  double initial_energy_ = 0.0;
};

// The guard on the structure's energy: throws EnergyGrowth when the account's balance error (the energy the
// structure holds beyond what its loads put in and its damping took out) exceeds `limit` times the energy moved
// so far (the largest of |work|, kinetic + strain, damped, |stabilisation| and the initial energy). Average-
// acceleration Newmark keeps the balance to round-off on a linear body and to about 4e-5 of the energy moved on the
// corotational elastic gate, so growth beyond a per cent is the integration creating energy. A loss (numerical
// dissipation, negative balance) never trips it.
class EnergyGrowth : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
void check_energy_growth(const EnergyAccount& account, double limit);

}  // namespace mpsfem::structure
