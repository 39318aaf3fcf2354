// Corotational beam: consistent tangent, the cantilever elastica under a tip load, and the
// stiffness-proportional damping on the deformation rates (settles to the static answer, leaves a
// rigid rotation undamped).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "beam_fixtures.hpp"
#include "mpsfem/structure/beam_element.hpp"
#include "mpsfem/structure/damping.hpp"
#include "mpsfem/structure/energy.hpp"
#include "mpsfem/structure/newmark.hpp"
#include "mpsfem/structure/static_solver.hpp"
#include "mpsfem/structure/system.hpp"

namespace mpsfem::structure {
namespace {

using testing::node_dof;
using testing::strip;

TEST(StructureCorotational, TangentIsTheDerivativeOfTheInternalForce) {
  const BeamSection section{2e9, 1.7e4, 78.0};
  const ElementGeometry geometry{{0.1, 0.2}, {0.5, 0.5}};
  Vector6 d;
  d << 0.01, -0.02, 0.4, -0.15, 0.1, 0.9;  // a large rotation of the chord and of both ends
  const Matrix6 tangent = corotational_response(section, geometry, d).tangent;
  const double h = 1e-7;
  for (int j = 0; j < 6; ++j) {
    const Vector6 step = h * Vector6::Unit(j);
    const Vector6 derivative = (corotational_response(section, geometry, d + step).internal_force -
                                corotational_response(section, geometry, d - step).internal_force) / (2 * h);
    EXPECT_LT((derivative - tangent.col(j)).norm(), 1e-6 * tangent.norm()) << "column " << j;
  }
}

TEST(StructureCorotational, RigidRotationStoresNoEnergy) {
  const BeamSection section{2e9, 1.7e4, 78.0};
  const ElementGeometry geometry{{0.0, 0.0}, {1.0, 0.0}};
  const double angle = 2.5;
  Vector6 d;
  d << 0, 0, angle, std::cos(angle) - 1, std::sin(angle), angle;
  const CorotationalResponse r = corotational_response(section, geometry, d);
  EXPECT_LT(r.internal_force.norm(), 1e-6);
  EXPECT_LT(r.strain_energy, 1e-12);
}

// A Newmark step's deformation rates a1 (e(d) - e_n) + offset: the damping tangent is the
// derivative of the damping force, and a rigid increment from d_n gives no force at all.
TEST(StructureCorotationalDamping, TangentIsTheDerivativeOfTheDampingForce) {
  const BeamSection section{2e9, 1.7e4, 78.0};
  const ElementGeometry geometry{{0.1, 0.2}, {0.5, 0.5}};
  Vector6 dn, vn, an, d;
  dn << 0.01, -0.02, 0.4, -0.15, 0.1, 0.9;
  vn << 0.3, -0.2, 1.0, 0.5, 0.7, -2.0;
  an << -3.0, 1.0, 4.0, 2.0, -5.0, 1.0;
  d = dn + 0.01 * vn;
  const double a1 = 300.0, a4 = 0.5, a5 = 1e-3, alpha2 = 0.01;
  const CorotationalDeformation n = corotational_deformation(geometry, dn, vn, an);
  const Eigen::Vector3d offset = -(a1 * n.deformation + a4 * n.rate + a5 * n.acceleration);
  const CorotationalDamping r = corotational_damping(section, geometry, d, offset, a1, alpha2);
  const double h = 1e-7;
  for (int j = 0; j < 6; ++j) {
    const Vector6 step = h * Vector6::Unit(j);
    const Vector6 derivative = (corotational_damping(section, geometry, d + step, offset, a1, alpha2).force -
                                corotational_damping(section, geometry, d - step, offset, a1, alpha2).force) / (2 * h);
    EXPECT_LT((derivative - r.tangent.col(j)).norm(), 1e-6 * r.tangent.norm()) << "column " << j;
  }
  // The second rate is the derivative of the rate B v along the motion.
  const double dt = 1e-6;
  const Eigen::Vector3d ahead = corotational_deformation(geometry, dn + dt * vn, vn + dt * an, an).rate;
  const Eigen::Vector3d behind = corotational_deformation(geometry, dn - dt * vn, vn - dt * an, an).rate;
  EXPECT_LT(((ahead - behind) / (2 * dt) - n.acceleration).norm(), 1e-6 * n.acceleration.norm());
}

TEST(StructureCorotationalDamping, RigidIncrementAndRigidVelocityAreNotDamped) {
  const BeamSection section{2e9, 1.7e4, 78.0};
  const ElementGeometry geometry{{0.0, 0.0}, {1.0, 0.0}};
  const auto rotated = [](double angle) {  // the chord rotated rigidly about the start node
    Vector6 d;
    d << 0, 0, angle, std::cos(angle) - 1, std::sin(angle), angle;
    return d;
  };
  const double omega = 3.0;
  const auto rigid_velocity = [omega](double angle) {
    Vector6 v;
    v << 0, 0, omega, -omega * std::sin(angle), omega * std::cos(angle), omega;
    return v;
  };
  // At a state: a rigid velocity at 1.1 rad has no deformation rate; at d = 0 the force is alpha2 K v.
  const CorotationalDeformation at = corotational_deformation(geometry, rotated(1.1), rigid_velocity(1.1), Vector6::Zero());
  EXPECT_LT(at.rate.norm(), 1e-12);
  const Vector6 v = (Vector6() << 0.1, -0.3, 0.2, 0.4, 0.5, -0.6).finished();
  const CorotationalDamping linear =
      corotational_damping(section, geometry, Vector6::Zero(),
                           corotational_deformation(geometry, Vector6::Zero(), v, Vector6::Zero()).rate, 0.0, 0.01);
  EXPECT_LT((linear.force - 0.01 * linear_stiffness(section, geometry) * v).norm(), 1e-9 * linear.force.norm());
  // Over a step: a rigid increment of 0.3 rad from a rigidly moving state gives no force (the
  // rates a1 (e - e_n) - a4 edot_n are zero); the state's rates alone would not see that.
  const CorotationalDeformation n = corotational_deformation(geometry, rotated(1.1), rigid_velocity(1.1), Vector6::Zero());
  const double a1 = 200.0, a4 = 1.0;
  const Eigen::Vector3d offset = -(a1 * n.deformation + a4 * n.rate);
  EXPECT_LT(corotational_damping(section, geometry, rotated(1.4), offset, a1, 0.01).force.norm(), 1e-6);
}

// A cantilever under a suddenly applied tip load P = 5 EI / L^2 (tip rotation about 1.3 rad),
// Rayleigh damping ratio 0.9 at 1 and 20 Hz: it must settle to the static corotational answer
// of the same discretisation. With alpha2 on the reference stiffness (before issue 32) the
// axial damping EA alpha2 resisted the tip's shortening and the tip was 65% short after 3 s
// (35% after 30 s, dt = 0.01).
TEST(StructureCorotationalDamping, DampedCantileverSettlesToTheStaticDeflection) {
  BodySpec body = strip(20, Support::Clamped, Support::Free);
  body.nonlinear = true;
  body.damping = rayleigh_from_ratios(0.9, 0.9, 1.0, 20.0);
  const BeamModel model({body});
  const BeamSystem system(model);
  Eigen::VectorXd load = Eigen::VectorXd::Zero(model.dof_count());
  load[node_dof(model, 0, 20, 1)] = -5.0 * model.elements.front().section.EI;
  const Eigen::VectorXd force = system.restrict(load);
  StaticSettings settings;
  settings.increments = 10;
  const Eigen::VectorXd expected = solve_static(system, force, settings);

  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(system.size());
  const double dt = 0.002;
  Newmark newmark(system, dt, initial_state(system, zero, zero, force));
  EnergyAccount energy(system, newmark.state(), force);
  for (int n = 0; n < 1500; ++n) {  // 3 s
    newmark.step(force);
    energy.record(newmark.state(), force, nullptr, &newmark.damping_force());
  }
  const Eigen::VectorXd y = newmark.state().displacement;
  const int tip = node_dof(model, 0, 20, 1);
  const double tip_error = std::abs(system.expand(y)[tip] / system.expand(expected)[tip] - 1.0);
  const double error = (y - expected).norm() / expected.norm();
  RecordProperty("tip_deflection_error", testing::figure(tip_error));
  RecordProperty("displacement_error", testing::figure(error));
  EXPECT_LT(tip_error, 1e-8);  // measured 4e-10 (the Newton tolerances, 1e-8 of the load, set the floor)
  EXPECT_LT(error, 1e-7);      // measured 4e-9
  // At rest under the load the work done went into strain energy and dissipation; the booked
  // dissipation (trapezoidal, of the steps' forces) is off by 2.3% here (0.26% at dt = 1e-3,
  // but 15 times the work at dt = 0.01, 0.1 rad of rotation per step: see CASE.md).
  RecordProperty("balance_over_work", testing::figure(energy.balance_error() / energy.energies().external));
  EXPECT_LT(std::abs(energy.balance_error()) / energy.energies().external, 0.05);
}

// A free beam spinning rigidly at 1 rad/s about its centre, alpha2 alone (the cantilever's,
// 0.0136 s): a quarter turn later it has turned a quarter turn, kept its kinetic energy and
// dissipated nothing (to the booking's accuracy).
TEST(StructureCorotationalDamping, RigidRotationOfAFreeBeamIsNotDamped) {
  BodySpec body = strip(10, Support::Free, Support::Free);
  body.nonlinear = true;
  body.damping = {0.0, rayleigh_from_ratios(0.9, 0.9, 1.0, 20.0).stiffness};
  const BeamModel model({body});
  const BeamSystem system(model);
  const double omega = 1.0;
  Eigen::VectorXd velocity = Eigen::VectorXd::Zero(model.dof_count());
  for (int node = 0; node <= 10; ++node) {
    velocity[node_dof(model, 0, node, 1)] = omega * (model.positions[node].x() - 0.5);
    velocity[node_dof(model, 0, node, 2)] = omega;
  }
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(system.size());
  const double dt = 0.005;
  Newmark newmark(system, dt, initial_state(system, zero, system.restrict(velocity), zero));
  EnergyAccount energy(system, newmark.state(), zero);
  const double kinetic = energy.energies().kinetic;
  const int steps = static_cast<int>(std::lround(std::numbers::pi / 2 / omega / dt));
  for (int n = 0; n < steps; ++n) {
    newmark.step(zero);
    energy.record(newmark.state(), zero, nullptr, &newmark.damping_force());
  }
  const double turned = system.expand(newmark.state().displacement)[node_dof(model, 0, 5, 2)];
  RecordProperty("turned_rad", testing::figure(turned));
  RecordProperty("dissipated_over_kinetic", testing::figure(energy.energies().damping / kinetic));
  RecordProperty("kinetic_change", testing::figure(energy.energies().kinetic / kinetic - 1.0));
  // Measured: 1.5703 rad, the booked dissipation -9.5e-6 and the kinetic energy -9.6e-7 of the
  // initial kinetic energy. With alpha2 on the reference stiffness (before issue 32) the beam
  // turned 0.004 rad and lost all its kinetic energy (93% booked as dissipated).
  EXPECT_NEAR(turned, std::numbers::pi / 2, 1e-2);
  EXPECT_LT(std::abs(energy.energies().damping) / kinetic, 1e-4);
  EXPECT_NEAR(energy.energies().kinetic / kinetic, 1.0, 1e-5);
}

// Inextensible elastica of a cantilever (s in [0, 1], L = 1) under a tip load P normal
// to the reference axis: phi'' = -k cos(phi), phi(0) = 0, phi'(1) = 0, k = P L^2 / EI,
// phi the magnitude of the rotation. Shooting on phi'(0) in [0, k] by bisection.
struct Elastica {
  double tip_rotation;  // magnitude [rad]
  double axial;         // x(1) - 1 (shortening, negative)
  double transverse;    // deflection magnitude
};

Elastica solve_elastica(double k) {
  struct Point {
    double phi, dphi, x, y;
  };
  const auto rate = [k](const Point& p) { return Point{p.dphi, -k * std::cos(p.phi), std::cos(p.phi), std::sin(p.phi)}; };
  const auto integrate = [&](double slope) {
    const int steps = 4000;
    const double h = 1.0 / steps;
    Point p{0.0, slope, 0.0, 0.0};
    const auto add = [](const Point& a, const Point& b, double s) {
      return Point{a.phi + s * b.phi, a.dphi + s * b.dphi, a.x + s * b.x, a.y + s * b.y};
    };
    for (int i = 0; i < steps; ++i) {  // classical Runge-Kutta
      const Point k1 = rate(p), k2 = rate(add(p, k1, h / 2)), k3 = rate(add(p, k2, h / 2)), k4 = rate(add(p, k3, h));
      p = add(add(add(add(p, k1, h / 6), k2, h / 3), k3, h / 3), k4, h / 6);
    }
    return p;
  };
  double low = 0.0, high = k;  // phi'(1) < 0 at slope 0, >= 0 at slope k
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (low + high);
    (integrate(mid).dphi < 0.0 ? low : high) = mid;
  }
  const Point tip = integrate(0.5 * (low + high));
  return {tip.phi, tip.x - 1.0, tip.y};
}

class StructureElastica : public ::testing::TestWithParam<double> {};

TEST_P(StructureElastica, CantileverTipLoadWithin1Percent) {
  const double k = GetParam();
  BodySpec body = strip(20, Support::Clamped, Support::Free);
  body.nonlinear = true;
  const BeamModel model({body});
  const BeamSystem system(model);
  const BeamSection s = model.elements.front().section;
  Eigen::VectorXd load = Eigen::VectorXd::Zero(model.dof_count());
  load[node_dof(model, 0, 20, 1)] = -k * s.EI;  // P = k EI / L^2, downwards, fixed direction
  StaticSettings settings;
  settings.increments = 10;
  const Eigen::VectorXd y = system.expand(solve_static(system, system.restrict(load), settings));

  const Elastica exact = solve_elastica(k);
  RecordProperty("u_v_theta_ratios", testing::figure(y[node_dof(model, 0, 20, 0)] / exact.axial) + " " +
                                          testing::figure(-y[node_dof(model, 0, 20, 1)] / exact.transverse) + " " +
                                          testing::figure(-y[node_dof(model, 0, 20, 2)] / exact.tip_rotation));
  EXPECT_NEAR(y[node_dof(model, 0, 20, 0)] / exact.axial, 1.0, 0.01);
  EXPECT_NEAR(-y[node_dof(model, 0, 20, 1)] / exact.transverse, 1.0, 0.01);
  EXPECT_NEAR(-y[node_dof(model, 0, 20, 2)] / exact.tip_rotation, 1.0, 0.01);
}

INSTANTIATE_TEST_SUITE_P(LoadParameter, StructureElastica, ::testing::Values(1.0, 2.0, 5.0),
                         [](const auto& info) { return "PL2overEI_" + std::to_string(static_cast<int>(info.param)); });

}  // namespace
}  // namespace mpsfem::structure
