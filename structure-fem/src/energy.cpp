#include "mpsfem/structure/energy.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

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

void check_energy_growth(const EnergyAccount& account, double limit) {
  const Energies& e = account.energies();
  const double moved = std::max({std::abs(e.external), e.kinetic + e.strain, e.damping, std::abs(e.stabilisation),
                                 std::abs(account.initial_energy())});
  const double growth = account.balance_error();
  // The floor keeps round-off at rest (all terms near zero) from counting as growth.
  if (growth <= limit * moved + 1e-12) return;
  throw EnergyGrowth(fmt::format(
      "the energy of the structure grew {:.4g} J/m beyond what its loads put in (kinetic {:.4g} + strain {:.4g} + "
      "damped {:.4g} - work {:.4g} - stabilisation {:.4g} - initial {:.4g}), {:.3g}% of the energy moved ({:.4g} "
      "J/m), above the {:g}% of [structure] energy_growth_limit: the time integration is creating energy; a smaller "
      "[time] dt or [coupling] substeps may help",
      growth, e.kinetic, e.strain, e.damping, e.external, e.stabilisation, account.initial_energy(),
      100.0 * growth / std::max(moved, 1e-300), moved, 100.0 * limit));
}

}  // namespace mpsfem::structure
