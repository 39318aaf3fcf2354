// Global matrices and vectors of a BeamModel over all dofs (3 per node, node-major).
// Supports are imposed by elimination: full = basis * free (see constraint_basis),
// so the reduced matrices basis^T K basis stay symmetric positive (semi)definite.
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <cstddef>
#include <functional>

#include "mpsfem/structure/beam_model.hpp"

namespace mpsfem::structure {

using SparseMatrix = Eigen::SparseMatrix<double>;

struct LinearMatrices {
  SparseMatrix stiffness;
  SparseMatrix mass;
  // per body: alpha1 M_body + alpha2 K_body; alpha1 M_body alone for a corotational body, whose
  // alpha2 part is the deformational damping force (assemble_deformational_damping)
  SparseMatrix damping;
};
LinearMatrices assemble_linear(const BeamModel& model);

// The added-mass stabilisation M_a over all dofs: per element projected_mass of the body's
// added_mass on its added_mass_direction (the element blocks have the pattern of the mass
// matrix, explicit zeros included). Empty (no entries) when no body has added_mass > 0.
SparseMatrix assemble_added_mass(const BeamModel& model);

// Internal force, tangent stiffness and strain energy at full displacement `y`:
// corotational for nonlinear bodies, K_e y_e for linear ones.
struct InternalForce {
  Eigen::VectorXd force;
  SparseMatrix tangent;
  double strain_energy = 0.0;
};
InternalForce assemble_internal_force(const BeamModel& model, const Eigen::VectorXd& y, bool with_tangent);
// The same force and strain energy; each element's 6 x 6 tangent (global frame) goes to
// `element_tangent(element index, tangent)` instead of into `tangent`.
using ElementTangentSink = std::function<void(std::size_t, const Matrix6&)>;
InternalForce assemble_internal_force(const BeamModel& model, const Eigen::VectorXd& y,
                                      const ElementTangentSink& element_tangent);

// The stiffness-proportional damping of the corotational bodies (corotational_damping: it acts
// on the rates of the elements' local deformations e, so a rigid motion is not damped).
// Per element, the rates are edot(y) = rate * e(y) + offset; the offsets (3 per element, element
// order) of a Newmark step from (y_n, v_n, a_n) are -(a1 e_n + a4 edot_n + a5 eddot_n), and
// a1 = a5 = 0, a4 = -1 give the rates B v at the state (y_n, v_n) itself.
struct DeformationRateStart {
  const Eigen::VectorXd& displacement;
  const Eigen::VectorXd& velocity;
  const Eigen::VectorXd* acceleration;  // may be null when a5 = 0
  double a1, a4, a5;
};
Eigen::VectorXd deformation_rate_offsets(const BeamModel& model, const DeformationRateStart& start);
// The damping force at full displacement y; `element_tangent` (when given) gets each element's
// derivative in y at fixed offsets. Zero where no corotational body has alpha2 != 0.
Eigen::VectorXd assemble_deformational_damping(const BeamModel& model, const Eigen::VectorXd& y,
                                               const Eigen::VectorXd& offsets, double rate,
                                               const ElementTangentSink& element_tangent);
bool has_deformational_damping(const BeamModel& model);  // some corotational body has alpha2 != 0

// Columns span the admissible displacements: one unit column per free dof; a roller's
// u, v share one column, the unit tangent (-n_y, n_x) of its blocked normal n.
SparseMatrix constraint_basis(const BeamModel& model);

// Consistent nodal forces and moments of a uniform line load q [N/m per m depth, global
// x/y] on one body (all bodies when body < 0).
Eigen::VectorXd uniform_line_load(const BeamModel& model, int body, const Eigen::Vector2d& q);

// Self weight: the line load rho A g on every body.
Eigen::VectorXd gravity_load(const BeamModel& model, const Eigen::Vector2d& gravity);

}  // namespace mpsfem::structure
