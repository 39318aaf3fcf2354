// Static deflections against Euler-Bernoulli closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "beam_fixtures.hpp"
#include "mpsfem/structure/assembly.hpp"
#include "mpsfem/structure/static_solver.hpp"
#include "mpsfem/structure/system.hpp"

namespace mpsfem::structure {
namespace {

using testing::node_dof;
using testing::strip;

constexpr double kStaticTolerance = 0.005;  // 0.5 % of the closed form

double relative_error(double value, double reference) { return std::abs(value / reference - 1.0); }

// Full displacement vector of a linear static solve under a full load vector.
Eigen::VectorXd static_displacement(const BeamModel& model, const Eigen::VectorXd& full_load) {
  const BeamSystem system(model);
  return system.expand(solve_static(system, system.restrict(full_load)));
}

TEST(StructureStatic, CantileverTipLoad) {
  const BeamModel model({strip(10, Support::Clamped, Support::Free)});
  const BeamSection s = model.elements.front().section;
  const double P = -100.0, L = 1.0;
  Eigen::VectorXd load = Eigen::VectorXd::Zero(model.dof_count());
  load[node_dof(model, 0, 10, 1)] = P;
  const Eigen::VectorXd y = static_displacement(model, load);
  const double tip = P * L * L * L / (3.0 * s.EI);
  const double rotation = P * L * L / (2.0 * s.EI);
  EXPECT_LT(relative_error(y[node_dof(model, 0, 10, 1)], tip), kStaticTolerance);
  EXPECT_LT(relative_error(y[node_dof(model, 0, 10, 2)], rotation), kStaticTolerance);
}

TEST(StructureStatic, CantileverUniformLoad) {
  const BeamModel model({strip(10, Support::Clamped, Support::Free)});
  const BeamSection s = model.elements.front().section;
  const double q = -50.0, L = 1.0;
  const Eigen::VectorXd y = static_displacement(model, uniform_line_load(model, 0, {0.0, q}));
  EXPECT_LT(relative_error(y[node_dof(model, 0, 10, 1)], q * std::pow(L, 4) / (8.0 * s.EI)), kStaticTolerance);
  EXPECT_LT(relative_error(y[node_dof(model, 0, 10, 2)], q * std::pow(L, 3) / (6.0 * s.EI)), kStaticTolerance);
}

TEST(StructureStatic, InclinedCantileverTipLoadNormalToAxis) {
  // The same cantilever rotated by 30 degrees: the element transformation must not matter.
  BodySpec body = strip(8, Support::Clamped, Support::Free);
  const Eigen::Vector2d axis(std::cos(std::numbers::pi / 6), std::sin(std::numbers::pi / 6));
  body.end = axis;
  const BeamModel model({body});
  const BeamSection s = model.elements.front().section;
  const Eigen::Vector2d normal(-axis.y(), axis.x());
  Eigen::VectorXd load = Eigen::VectorXd::Zero(model.dof_count());
  load.segment<2>(node_dof(model, 0, 8, 0)) = 100.0 * normal;
  const Eigen::VectorXd y = static_displacement(model, load);
  const double deflection = normal.dot(y.segment<2>(node_dof(model, 0, 8, 0)));
  EXPECT_LT(relative_error(deflection, 100.0 / (3.0 * s.EI)), kStaticTolerance);
}

TEST(StructureStatic, TwoSpanBeamOnAnInteriorSupport) {
  // Pinned at both ends and at mid-length: by symmetry each span is a propped cantilever,
  // whose deflection at mid-span is q l^4 / (192 EI) with l = L / 2.
  BodySpec body = strip(20, Support::Pinned, Support::Roller);
  body.node_supports = {{10, Support::Roller}};
  const BeamModel model({body});
  const BeamSection s = model.elements.front().section;
  const double q = -50.0, l = 0.5;
  const Eigen::VectorXd y = static_displacement(model, uniform_line_load(model, 0, {0.0, q}));
  EXPECT_LT(relative_error(y[node_dof(model, 0, 5, 1)], q * std::pow(l, 4) / (192.0 * s.EI)), kStaticTolerance);
  EXPECT_DOUBLE_EQ(y[node_dof(model, 0, 10, 1)], 0.0);
  EXPECT_NEAR(y[node_dof(model, 0, 10, 2)], 0.0, 1e-12);  // no rotation over the middle support
}

TEST(StructureStatic, PinnedRollerUniformLoadMidspan) {
  // Simply supported: 5 q L^4 / (384 EI); the roller must let the span slide axially.
  const BeamModel model({strip(10, Support::Pinned, Support::Roller)});
  const BeamSection s = model.elements.front().section;
  const double q = -50.0;
  const Eigen::VectorXd y = static_displacement(model, uniform_line_load(model, 0, {0.0, q}));
  EXPECT_LT(relative_error(y[node_dof(model, 0, 5, 1)], 5.0 * q / (384.0 * s.EI)), kStaticTolerance);
  EXPECT_DOUBLE_EQ(y[node_dof(model, 0, 10, 1)], 0.0);
}

}  // namespace
}  // namespace mpsfem::structure
