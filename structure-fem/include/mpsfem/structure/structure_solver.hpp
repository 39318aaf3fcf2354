// The structure as the executable drives it: the beam model, its reduced system, the
// Newmark integrator and the energy account, all in full nodal arrays (m x 3 rows of
// u, v, theta / Fx, Fy, Mz). Self weight is added to every external load.
#pragma once

#include <memory>
#include <optional>
#include <utility>

#include "mpsfem/structure/beam_model.hpp"
#include "mpsfem/structure/energy.hpp"
#include "mpsfem/structure/newmark.hpp"
#include "mpsfem/structure/system.hpp"

namespace mpsfem::structure {

class StructureSolver {
 public:
  // energy_growth_limit: the guard of check_energy_growth() after every step (energy.hpp).
  StructureSolver(std::vector<BodySpec> bodies, NewmarkParameters newmark, NewtonSettings newton,
                  Eigen::Vector2d gravity, double energy_growth_limit = 0.01);
  StructureSolver(const StructureSolver&) = delete;  // system_ refers to model_
  StructureSolver& operator=(const StructureSolver&) = delete;

  // At rest and undeformed at t = 0 under `external` (the acceleration balances it).
  void start(double dt, const Eigen::VectorXd& external);
  // One step of size dt ending under `external`. With an added mass and `expected_velocity` (full nodal
  // velocities at the step's end: the motion the fluid load was computed with) the step compensates with
  // the acceleration that reaches that velocity instead of a_n; where the answer's velocity equals it (a
  // converged implicit window) M_a drops out and the step is that of the plain equation of motion.
  StepReport advance(double dt, const Eigen::VectorXd& external, const Eigen::VectorXd* expected_velocity = nullptr);

  // A run resumed at a step whose full nodal state, external load (without self weight) and
  // energy account were saved (StructureOutput's rows): as start(), but from there.
  struct ResumePoint {
    Eigen::VectorXd displacement, velocity, acceleration, load, stabilisation_force;  // full nodal
    Energies energies;
    double initial_energy = 0.0;
  };
  void resume(double dt, const ResumePoint& point);

  // Everything a step changes: the integrator's state (displacement, velocity, acceleration; the
  // added-mass load and the Newmark history follow from them) and the energy account with its
  // accumulated work and dissipation. Not the step size: every advance() names its own. A
  // checkpoint belongs to the solver that made it (the account refers to its system).
  class Checkpoint {
    friend class StructureSolver;
    Checkpoint(DynamicState state, EnergyAccount energy) : state_(std::move(state)), energy_(std::move(energy)) {}
    DynamicState state_;
    EnergyAccount energy_;
  };
  Checkpoint checkpoint() const;
  // Returns to the checkpoint's state: the steps that follow compute what they computed after it.
  void restore(const Checkpoint& checkpoint);

  const BeamModel& model() const { return model_; }
  Eigen::VectorXd displacement() const { return system_.expand(integrator().state().displacement); }
  Eigen::VectorXd velocity() const { return system_.expand(integrator().state().velocity); }
  Eigen::VectorXd acceleration() const { return system_.expand(integrator().state().acceleration); }
  const EnergyAccount& energy() const { return *energy_; }
  // The added-mass stabilisation force at the last step, full nodal (zero without an added mass).
  Eigen::VectorXd stabilisation_force() const;

 private:
  const Newmark& integrator() const;
  Eigen::VectorXd reduced_load(const Eigen::VectorXd& external) const;

  BeamModel model_;
  BeamSystem system_;
  NewmarkParameters newmark_;
  NewtonSettings newton_;
  Eigen::VectorXd gravity_load_;
  std::optional<Newmark> integrator_;
  std::optional<EnergyAccount> energy_;
  double energy_growth_limit_;
};

}  // namespace mpsfem::structure
