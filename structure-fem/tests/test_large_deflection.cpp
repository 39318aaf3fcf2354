// Corotational beam: consistent tangent, and the cantilever elastica under a tip load.
#include <gtest/gtest.h>

#include <cmath>

#include "beam_fixtures.hpp"
#include "mpsfem/structure/beam_element.hpp"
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
