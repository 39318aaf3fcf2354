// Newmark time integration: energy conservation, period, Rayleigh damping, order in dt.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "beam_fixtures.hpp"
#include "mpsfem/structure/damping.hpp"
#include "mpsfem/structure/energy.hpp"
#include "mpsfem/structure/modal.hpp"
#include "mpsfem/structure/newmark.hpp"
#include "mpsfem/structure/static_solver.hpp"

namespace mpsfem::structure {
namespace {

using testing::node_dof;
using testing::strip;

constexpr double kPi = std::numbers::pi;

// Free vibration from `start` (at rest): returns the tip deflection history.
struct FreeVibration {
  std::vector<double> tip;
  double worst_energy_error = 0.0;  // max |balance error| / initial energy
};

FreeVibration vibrate(const BeamSystem& system, const Eigen::VectorXd& start, double dt, int steps, int tip_dof) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(system.size());
  Newmark newmark(system, dt, initial_state(system, start, zero, zero));
  EnergyAccount energy(system, newmark.state(), zero);
  FreeVibration out;
  const Eigen::VectorXd tip_full = Eigen::VectorXd::Unit(system.model().dof_count(), tip_dof);
  const Eigen::VectorXd tip = system.restrict(tip_full);  // picks the free dof of the tip
  for (int n = 0; n < steps; ++n) {
    newmark.step(zero);
    energy.record(newmark.state(), zero);
    out.tip.push_back(tip.dot(newmark.state().displacement));
    out.worst_energy_error = std::max(out.worst_energy_error, std::abs(energy.balance_error()) / energy.initial_energy());
  }
  return out;
}

// Mean period from upward zero crossings (linear interpolation between samples).
double mean_period(const std::vector<double>& x, double dt) {
  std::vector<double> crossings;
  for (std::size_t n = 1; n < x.size(); ++n)
    if (x[n - 1] < 0.0 && x[n] >= 0.0) crossings.push_back((n - 1 + x[n - 1] / (x[n - 1] - x[n])) * dt);
  return (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
}

TEST(StructureDynamics, UndampedEnergyConservedOver1000Periods) {
  // Released from the static tip-load shape, so every mode takes part, the stiff ones
  // with omega dt >> 1: average-acceleration Newmark conserves energy for all of them.
  const BeamModel model({strip(4, Support::Clamped, Support::Free)});
  const BeamSystem system(model);
  const double period = 2 * kPi / natural_modes(system.stiffness(), system.mass(), 1).omega[0];
  Eigen::VectorXd tip_load = Eigen::VectorXd::Zero(model.dof_count());
  tip_load[node_dof(model, 0, 4, 1)] = -100.0;
  const Eigen::VectorXd start = solve_static(system, system.restrict(tip_load));
  const int steps_per_period = 20;
  const FreeVibration run = vibrate(system, start, period / steps_per_period, 1000 * steps_per_period,
                                    node_dof(model, 0, 4, 1));
  RecordProperty("worst_energy_error", testing::figure(run.worst_energy_error));
  EXPECT_LT(run.worst_energy_error, 1e-8);
}

// Issue 33: the guard on energy growth. A state that moves without any load having done work holds energy from
// nowhere: the guard stops it and says how much, against what, and which key sets the limit. The free vibration of
// 1000 periods above keeps its balance to 1e-8 and passes the same guard at every step.
TEST(StructureDynamics, EnergyGuardStopsAStateThatHoldsEnergyNoLoadPutIn) {
  const BeamModel model({strip(4, Support::Clamped, Support::Free)});
  const BeamSystem system(model);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(system.size());
  EnergyAccount account(system, initial_state(system, zero, zero, zero), zero);
  DynamicState moving{zero, Eigen::VectorXd::Constant(system.size(), 1e-3), zero};
  account.record(moving, zero);
  ASSERT_GT(account.balance_error(), 0.0);
  std::string message;
  try {
    check_energy_growth(account, 0.01);
  } catch (const EnergyGrowth& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("the energy of the structure grew"), std::string::npos) << message;
  EXPECT_NE(message.find("kinetic"), std::string::npos) << message;
  EXPECT_NE(message.find("[structure] energy_growth_limit"), std::string::npos) << message;
}

TEST(StructureDynamics, EnergyGuardLetsAConservedOrDampedMotionPass) {
  const BeamModel model({strip(4, Support::Clamped, Support::Free)});
  const BeamSystem system(model);
  Eigen::VectorXd tip_load = Eigen::VectorXd::Zero(model.dof_count());
  tip_load[node_dof(model, 0, 4, 1)] = -100.0;
  const Eigen::VectorXd start = solve_static(system, system.restrict(tip_load));
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(system.size());
  const double period = 2 * kPi / natural_modes(system.stiffness(), system.mass(), 1).omega[0];
  Newmark newmark(system, period / 20, initial_state(system, start, zero, zero));
  EnergyAccount account(system, newmark.state(), zero);
  for (int n = 0; n < 400; ++n) {
    newmark.step(zero);
    account.record(newmark.state(), zero);
    ASSERT_NO_THROW(check_energy_growth(account, 1e-6)) << "step " << n;  // even a limit 1e4 times tighter
  }
  // Energy lost (numerical dissipation, a negative balance) is never growth.
  DynamicState at_rest{zero, zero, zero};
  account.record(at_rest, zero);
  EXPECT_LT(account.balance_error(), 0.0);
  EXPECT_NO_THROW(check_energy_growth(account, 1e-6));
}

TEST(StructureDynamics, PeriodMatchesModalAnalysis) {
  // Starting from the first mode shape only that mode moves. The trapezoidal rule
  // lengthens the period to 2 pi / omega_h with omega_h dt = 2 atan(omega dt / 2).
  const BeamModel model({strip(10, Support::Clamped, Support::Free)});
  const BeamSystem system(model);
  const Modes modes = natural_modes(system.stiffness(), system.mass(), 1);
  const double omega = modes.omega[0], period = 2 * kPi / omega, dt = period / 50;
  const FreeVibration run = vibrate(system, modes.shapes.col(0), dt, 50 * 50, node_dof(model, 0, 10, 1));
  const double measured = mean_period(run.tip, dt);
  RecordProperty("period_over_modal", testing::figure(measured / period));
  EXPECT_NEAR(measured / period, 1.0, 5e-3);
  const double discrete = 2 * kPi * dt / (2 * std::atan(omega * dt / 2));
  EXPECT_NEAR(measured / discrete, 1.0, 1e-5);
}

TEST(StructureDynamics, RayleighLogDecrementMatchesRatio) {
  const double zeta = 0.02;
  BodySpec body = strip(10, Support::Clamped, Support::Free);
  const BeamModel undamped({body});
  const BeamSystem undamped_system(undamped);
  const Modes modes = natural_modes(undamped_system.stiffness(), undamped_system.mass(), 2);
  const double f1 = modes.omega[0] / (2 * kPi), f2 = modes.omega[1] / (2 * kPi);
  body.damping = rayleigh_from_ratios(zeta, zeta, f1, f2);
  const BeamModel model({body});
  const BeamSystem system(model);

  const double dt = 1.0 / f1 / 100;
  const int cycles = 10;
  const FreeVibration run = vibrate(system, modes.shapes.col(0), dt, 100 * cycles + 50, node_dof(model, 0, 10, 1));
  // Positive peaks, refined by a parabola through the three samples around each.
  std::vector<double> peaks;
  for (std::size_t n = 1; n + 1 < run.tip.size(); ++n) {
    const double a = run.tip[n - 1], b = run.tip[n], c = run.tip[n + 1];
    if (b > a && b >= c && b > 0.0) peaks.push_back(b + (a - c) * (a - c) / (8.0 * (2 * b - a - c)));
  }
  ASSERT_GE(peaks.size(), static_cast<std::size_t>(cycles));
  const double measured = std::log(peaks[0] / peaks[cycles - 1]) / (cycles - 1);
  const double expected = 2 * kPi * zeta / std::sqrt(1 - zeta * zeta);
  RecordProperty("log_decrement_over_expected", testing::figure(measured / expected));
  EXPECT_NEAR(measured / expected, 1.0, 0.02);
}

// m y'' + k y = F0 sin(W t), y(0) = y'(0) = 0: y = F0 / (k (1 - r^2)) (sin W t - r sin w t).
double oscillator_error(double dt, NewmarkParameters parameters) {
  const double m = 2.0, k = 2.0 * std::pow(2 * kPi, 2), F0 = 3.0, W = 1.3 * 2 * kPi, end = 2.0;
  const double w = std::sqrt(k / m), r = W / w;
  const auto matrix = [](double value) {
    SparseMatrix a(1, 1);
    a.insert(0, 0) = value;
    return a;
  };
  const LinearSystem system(matrix(m), SparseMatrix(1, 1), matrix(k));
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(1);
  Newmark newmark(system, dt, initial_state(system, zero, zero, zero), parameters);
  const int steps = static_cast<int>(std::lround(end / dt));
  for (int n = 1; n <= steps; ++n) newmark.step(Eigen::VectorXd::Constant(1, F0 * std::sin(W * n * dt)));
  const double exact = F0 / (k * (1 - r * r)) * (std::sin(W * end) - r * std::sin(w * end));
  return std::abs(newmark.state().displacement[0] - exact);
}

TEST(StructureDynamics, NewmarkIsSecondOrderInDt) {
  const double coarse = oscillator_error(0.01, {}), fine = oscillator_error(0.005, {});
  const double order = std::log2(coarse / fine);
  RecordProperty("order", testing::figure(order));
  EXPECT_GE(order, 1.8);
  EXPECT_LE(order, 2.2);
}

TEST(StructureDynamics, LinearAccelerationNewmarkIsSecondOrderToo) {
  // beta = 1/6, gamma = 1/2 (conditionally stable): checks the general coefficients a0..a7.
  const NewmarkParameters linear_acceleration{1.0 / 6.0, 0.5};
  const double order = std::log2(oscillator_error(0.01, linear_acceleration) / oscillator_error(0.005, linear_acceleration));
  EXPECT_GE(order, 1.8);
  EXPECT_LE(order, 2.2);
}

TEST(StructureDynamics, NonlinearNewmarkMatchesLinearAtSmallAmplitude) {
  // A tip deflection of 1e-6 L: the corotational run must follow the linear one to 1e-4.
  BodySpec body = strip(6, Support::Clamped, Support::Free);
  const BeamModel linear_model({body});
  body.nonlinear = true;
  const BeamModel nonlinear_model({body});
  const BeamSystem linear(linear_model), nonlinear(nonlinear_model);
  const double dt = 2 * kPi / natural_modes(linear.stiffness(), linear.mass(), 1).omega[0] / 40;
  Eigen::VectorXd load = Eigen::VectorXd::Zero(linear_model.dof_count());
  const BeamSection s = linear_model.elements.front().section;
  load[node_dof(linear_model, 0, 6, 1)] = -1e-6 * 3 * s.EI;  // static tip deflection 1e-6 m
  const Eigen::VectorXd force = linear.restrict(load), zero = Eigen::VectorXd::Zero(linear.size());
  Newmark a(linear, dt, initial_state(linear, zero, zero, zero));
  Newmark b(nonlinear, dt, initial_state(nonlinear, zero, zero, zero));
  for (int n = 0; n < 60; ++n) {
    a.step(force);
    const StepReport report = b.step(force);
    EXPECT_LE(report.iterations, 3);
  }
  EXPECT_LT((a.state().displacement - b.state().displacement).norm(), 1e-4 * a.state().displacement.norm());
}

}  // namespace
}  // namespace mpsfem::structure
