// The coupler's added-mass stabilisation of the implicit passes (protocol/SPEC.md, "What the coupler computes").
// A light body under a heavy fluid makes the pass map x -> x~ diverge along the body's normal: the fluid's
// reaction to an acceleration a is about -M_a a, so the Jacobian of x~ is -M_s^-1 M_a with a norm above 1 when
// the fluid moved is heavier than the body. Newton's step on r = x~ - x with that model is
//   x_next = x + W r,   W = (M_s + M_a)^-1 M_s = m_s / (m_s + m_a) on the normal translation and the rotation,
// 1 along the axis, with m_s = rho_s t the body's mass and m_a the added mass per unit area. The accelerations
// apply W wherever plain IQN-ILS and relaxation apply the identity (the first step, the part of the residual
// the history does not explain). At a converged window r = 0: the answer does not depend on m_a, and the
// structure keeps its plain equation of motion, whichever program solves it.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "interface_state.hpp"
#include "settings.hpp"

namespace mpsfem::coupler {

class AddedMassRelaxation {
 public:
  // nodes: the structure's nodes (reference positions, body indices into `bodies`, the structure's body names);
  // masses: the flexible bodies of the case; added_mass: m_a [kg/m^2], the same for every body.
  AddedMassRelaxation(const StructureNodes& nodes, const std::vector<std::string>& bodies,
                      const std::vector<BodyMass>& masses, double added_mass);
  // W r on the implicit scheme's vector (displacements, then velocities times the window; node-major u, v, theta).
  Eigen::VectorXd apply(const Eigen::VectorXd& residual) const;
  double ratio_of_body(std::size_t body) const { return body_ratio_[body]; }

 private:
  std::vector<double> body_ratio_;  // m_s / (m_s + m_a) per body
  std::vector<double> ratio_;       // the same per node (1 for a node of no body)
  std::vector<Vec2> normal_;    // the body's reference normal per node
};

}  // namespace mpsfem::coupler
