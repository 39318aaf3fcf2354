#include "mpsfem/structure/structure_solver.hpp"

#include <fmt/format.h>
#include <stdexcept>

#include "mpsfem/structure/assembly.hpp"

namespace mpsfem::structure {

StructureSolver::StructureSolver(std::vector<BodySpec> bodies, NewmarkParameters newmark, NewtonSettings newton,
                                 Eigen::Vector2d gravity, double energy_growth_limit)
    : model_(std::move(bodies)),
      system_(model_),
      newmark_(newmark),
      newton_(newton),
      gravity_load_(gravity_load(model_, gravity)),
      energy_growth_limit_(energy_growth_limit) {}

Eigen::VectorXd StructureSolver::reduced_load(const Eigen::VectorXd& external) const {
  if (external.size() != model_.dof_count())
    throw std::invalid_argument(
        fmt::format("structure load has {} entries, the model {} ({} nodes x 3)", external.size(), model_.dof_count(),
                    model_.node_count()));
  return system_.restrict(external + gravity_load_);
}

void StructureSolver::start(double dt, const Eigen::VectorXd& external) {
  const Eigen::VectorXd force = reduced_load(external);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(system_.size());
  DynamicState initial = initial_state(system_, zero, zero, force);
  integrator_.emplace(system_, dt, initial, newmark_, newton_);
  energy_.emplace(system_, initial, force);
}

StepReport StructureSolver::advance(double dt, const Eigen::VectorXd& external, const Eigen::VectorXd* expected_velocity) {
  if (!integrator_) throw std::logic_error("StructureSolver::advance before start");
  if (dt != integrator_->dt()) integrator_->set_dt(dt);
  const Eigen::VectorXd force = reduced_load(external);
  std::optional<Eigen::VectorXd> compensation;
  if (expected_velocity && system_.has_added_mass()) {
    if (expected_velocity->size() != model_.dof_count())
      throw std::invalid_argument(fmt::format("expected velocity has {} entries, the model {}", expected_velocity->size(),
                                              model_.dof_count()));
    compensation = integrator_->acceleration_reaching(system_.restrict(*expected_velocity));
  }
  const Eigen::VectorXd* with = compensation ? &*compensation : nullptr;
  const StepReport report = integrator_->step(force, with);
  energy_->record(integrator_->state(), force, with,
                  system_.has_deformational_damping() ? &integrator_->damping_force() : nullptr);
  check_energy_growth(*energy_, energy_growth_limit_);
  return report;
}

void StructureSolver::resume(double dt, const ResumePoint& point) {
  const DynamicState state{system_.restrict(point.displacement), system_.restrict(point.velocity),
                           system_.restrict(point.acceleration)};
  integrator_.emplace(system_, dt, state, newmark_, newton_);
  energy_.emplace(system_, state, reduced_load(point.load));
  energy_->resume(point.energies, point.initial_energy, system_.restrict(point.stabilisation_force));
}

Eigen::VectorXd StructureSolver::stabilisation_force() const {
  const Eigen::VectorXd& s = energy().stabilisation_force();
  return s.size() == 0 ? Eigen::VectorXd::Zero(model_.dof_count()) : system_.expand(s);
}

StructureSolver::Checkpoint StructureSolver::checkpoint() const { return {integrator().state(), *energy_}; }

void StructureSolver::restore(const Checkpoint& checkpoint) {
  if (!integrator_) throw std::logic_error("StructureSolver::restore before start");
  integrator_->set_state(checkpoint.state_);
  energy_.emplace(checkpoint.energy_);  // EnergyAccount refers to the system: copied anew, not assigned
}

const Newmark& StructureSolver::integrator() const {
  if (!integrator_) throw std::logic_error("StructureSolver: state read before start");
  return *integrator_;
}

}  // namespace mpsfem::structure
