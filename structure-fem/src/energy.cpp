#include "mpsfem/structure/energy.hpp"

namespace mpsfem::structure {

EnergyAccount::EnergyAccount(const StructuralSystem& system, const DynamicState& initial,
                             const Eigen::VectorXd& initial_force)
    : system_(system), previous_(initial), previous_force_(initial_force) {
  measure(initial);
  initial_energy_ = energies_.kinetic + energies_.strain;
  if (system_.has_added_mass()) previous_stabilisation_ = -(system_.added_mass() * initial.acceleration);
  if (system_.has_deformational_damping())
    previous_damping_ = system_.deformational_damping_at(initial.displacement, initial.velocity);
}

void EnergyAccount::measure(const DynamicState& state) {
  energies_.kinetic = 0.5 * state.velocity.dot(system_.mass() * state.velocity);
  energies_.strain = system_.internal_force(state.displacement, false).strain_energy;
}

void EnergyAccount::record(const DynamicState& now, const Eigen::VectorXd& force, const Eigen::VectorXd* compensation,
                           const Eigen::VectorXd* damping_force) {
  const Eigen::VectorXd increment = now.displacement - previous_.displacement;
  energies_.external += 0.5 * increment.dot(previous_force_ + force);
  energies_.damping += 0.5 * increment.dot(system_.damping() * (previous_.velocity + now.velocity));
  if (system_.has_deformational_damping()) {
    Eigen::VectorXd damping =
        damping_force ? *damping_force : system_.deformational_damping_at(now.displacement, now.velocity);
    energies_.damping += 0.5 * increment.dot(previous_damping_ + damping);
    previous_damping_ = std::move(damping);
  }
  if (system_.has_added_mass()) {
    Eigen::VectorXd stabilisation =
        -(system_.added_mass() * (now.acceleration - (compensation ? *compensation : previous_.acceleration)));
    energies_.stabilisation += 0.5 * increment.dot(previous_stabilisation_ + stabilisation);
    previous_stabilisation_ = std::move(stabilisation);
  }
  measure(now);
  previous_ = now;
  previous_force_ = force;
}

void EnergyAccount::resume(const Energies& accumulated, double initial_energy, const Eigen::VectorXd& stabilisation_force) {
  energies_.damping = accumulated.damping;
  energies_.external = accumulated.external;
  energies_.stabilisation = accumulated.stabilisation;
  initial_energy_ = initial_energy;
  if (system_.has_added_mass()) previous_stabilisation_ = stabilisation_force;
}

double EnergyAccount::balance_error() const {
  return energies_.kinetic + energies_.strain + energies_.damping - energies_.external - energies_.stabilisation -
         initial_energy_;
}

}  // namespace mpsfem::structure
