// The coupler's added-mass stabilisation (added_mass_relaxation.hpp): W on the normal translation and the rotation,
// 1 along the axis, and what it does to the implicit passes of a plate lighter than the fluid it moves.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>

#include "acceleration.hpp"
#include "added_mass_relaxation.hpp"

using namespace mpsfem::coupler;
using Eigen::VectorXd;

namespace {

// One body of `count` nodes from `start` to `end`.
StructureNodes beam(Vec2 start, Vec2 end, int count) {
  StructureNodes nodes;
  for (int i = 0; i < count; ++i) {
    nodes.position.push_back(start + (end - start) * (static_cast<double>(i) / (count - 1)));
    nodes.body.push_back(0);
  }
  return nodes;
}

// The pass map of a plate of mass m_s in a fluid that answers an acceleration with -m_a a, per unit area, in
// the interface vector's terms: each normal entry's answer is (f - m_a x) / m_s, axis entries answer f / m_s.
VectorXd plate_answer(const VectorXd& x, const StructureNodes& nodes, Vec2 normal, double ms, double ma) {
  VectorXd answer = x;
  const auto n = static_cast<Eigen::Index>(nodes.size());
  for (Eigen::Index half = 0; half < 2; ++half)
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Index at = 3 * (half * n + i);
      const Vec2 t = x.segment<2>(at);
      const double along_normal = normal.dot(t), force = 1e-3 * static_cast<double>(i + 1);
      const Vec2 along_axis = t - along_normal * normal;
      answer.segment<2>(at) = 0.5 * along_axis + (force - ma * along_normal) / ms * normal;
      answer(at + 2) = (force - ma * x(at + 2)) / ms;
    }
  return answer;
}

}  // namespace

TEST(AddedMassRelaxation, ScalesTheNormalTranslationAndTheRotationOnly) {
  const StructureNodes nodes = beam({0.0, 1.0}, {1.0, 1.0}, 3);  // along x: the normal is y
  const AddedMassRelaxation w(nodes, {"plate"}, {{"plate", 40.0}}, 80.0);
  VectorXd r = VectorXd::Ones(18);
  const VectorXd out = w.apply(r);
  for (int k = 0; k < 6; ++k) {
    EXPECT_DOUBLE_EQ(out(3 * k), 1.0);               // u: along the axis
    EXPECT_DOUBLE_EQ(out(3 * k + 1), 40.0 / 120.0);  // v: normal
    EXPECT_DOUBLE_EQ(out(3 * k + 2), 40.0 / 120.0);  // theta
  }
  // A tilted body: the component along its normal is scaled, the one along its axis kept.
  const StructureNodes tilted = beam({0.0, 0.0}, {1.0, 1.0}, 2);
  const AddedMassRelaxation wt(tilted, {"gate"}, {{"gate", 10.0}}, 30.0);
  VectorXd along_normal = VectorXd::Zero(12), along_axis = VectorXd::Zero(12);
  along_normal.segment<2>(0) = Vec2(-1.0, 1.0);
  along_axis.segment<2>(0) = Vec2(1.0, 1.0);
  EXPECT_LT((wt.apply(along_normal) - 0.25 * along_normal).norm(), 1e-15);
  EXPECT_LT((wt.apply(along_axis) - along_axis).norm(), 1e-15);
}

TEST(AddedMassRelaxation, NamesABodyTheCaseDoesNotDescribe) {
  const StructureNodes nodes = beam({0.0, 1.0}, {1.0, 1.0}, 3);
  try {
    AddedMassRelaxation(nodes, {"plate"}, {{"gate", 40.0}}, 80.0);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'plate'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("added_mass"), std::string::npos) << e.what();
  }
}

// A plate 15 times lighter than the fluid it moves: the plain passes diverge (the pass map's factor is -15 on the
// normal), relaxation with the model's W lands on the fixed point in one step when the model is right, and IQN-ILS
// with it converges in a few passes when the model is a third off; the converged answer is the plate's own.
TEST(AddedMassRelaxation, StabilisesTheImplicitPassesOfALightPlate) {
  const StructureNodes nodes = beam({0.0, 1.0}, {1.0, 1.0}, 5);
  const Vec2 normal(0.0, 1.0);
  const double ms = 8.0, ma = 120.0;
  const auto passes = [&](Acceleration& a, double model_ma, VectorXd& x) {
    const AddedMassRelaxation w(nodes, {"plate"}, {{"plate", ms}}, model_ma);
    a.stabilise_with(model_ma > 0.0 ? &w : nullptr);
    a.begin_window();
    x = VectorXd::Zero(30);
    for (int k = 1; k <= 60; ++k) {
      const VectorXd answer = plate_answer(x, nodes, normal, ms, ma);
      if (!answer.allFinite()) return 1000;
      if ((answer - x).norm() <= 1e-12 * std::max(answer.norm(), 1e-12)) return k;
      x = a.next(x, answer);
    }
    return 61;
  };
  VectorXd x;
  ConstantRelaxation plain(1.0);
  EXPECT_GT(passes(plain, 0.0, x), 60);
  ConstantRelaxation exact_model(1.0);
  EXPECT_LE(passes(exact_model, ma, x), 2);  // one step, and the pass that confirms it
  IqnIls iqn(1.0, 0);
  EXPECT_LE(passes(iqn, 80.0, x), 6);
  // The fixed point: normal entries f / (m_s + m_a), axis entries 0.
  const auto n = static_cast<Eigen::Index>(nodes.size());
  for (Eigen::Index i = 0; i < n; ++i)
    EXPECT_NEAR(x(3 * i + 1), 1e-3 * static_cast<double>(i + 1) / (ms + ma), 1e-12);
}
