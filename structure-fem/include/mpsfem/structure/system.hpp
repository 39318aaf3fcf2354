// Equations of motion M a + C v + g(y, v) + f_int(y) = F on the free dofs, as the time
// integrator and the static solver see them (g: the corotational bodies' deformational
// damping, zero for linear systems).
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <vector>

#include "mpsfem/structure/assembly.hpp"

namespace mpsfem::structure {

class StructuralSystem {
 public:
  virtual ~StructuralSystem() = default;
  virtual const SparseMatrix& mass() const = 0;
  virtual const SparseMatrix& damping() const = 0;  // the constant damping matrix C
  virtual const SparseMatrix& stiffness() const = 0;  // linear (reference-configuration) stiffness
  virtual bool nonlinear() const = 0;
  // f_int(y), its tangent (when asked) and the strain energy.
  virtual InternalForce internal_force(const Eigen::VectorXd& y, bool with_tangent) const;
  int size() const { return static_cast<int>(mass().rows()); }

  // The configuration-dependent damping g of corotational bodies (BeamSystem; without one
  // has_deformational_damping() is false and g = 0). It acts on the rates of the elements'
  // local deformations, edot(y) = rate * e(y) + offsets: for a Newmark step from (y_n, v_n, a_n)
  // rate = a1 and the offsets come from deformation_rate_offsets(y_n, v_n, &a_n, a1, a4, a5);
  // a1 = a5 = 0, a4 = -1 give the rates at the state (y_n, v_n) itself (damping_at).
  // `tangent` (when given): dg/dy at fixed offsets, symmetric, in the pattern of stiffness().
  virtual bool has_deformational_damping() const { return false; }
  virtual Eigen::VectorXd deformation_rate_offsets(const Eigen::VectorXd& y, const Eigen::VectorXd& v,
                                                   const Eigen::VectorXd* a, double a1, double a4, double a5) const;
  virtual Eigen::VectorXd deformational_damping(const Eigen::VectorXd& y, const Eigen::VectorXd& offsets, double rate,
                                                SparseMatrix* tangent) const;
  // g at the state (y, v), from the deformation rates B(y) v.
  Eigen::VectorXd deformational_damping_at(const Eigen::VectorXd& y, const Eigen::VectorXd& v) const {
    return deformational_damping(y, deformation_rate_offsets(y, v, nullptr, 0.0, -1.0, 0.0), 0.0, nullptr);
  }

  // Added-mass stabilisation M_a (CASE.md, `added_mass`): not part of the physical system
  // (mass(), damping() and the energy account leave it out); the integrator solves
  // (M + M_a) a_n+1 + C v_n+1 + f_int = F_n+1 + M_a a_n. Empty (0 entries) when none.
  const SparseMatrix& added_mass() const { return added_mass_; }
  bool has_added_mass() const { return added_mass_.nonZeros() > 0; }

 protected:
  SparseMatrix added_mass_;
};

// Given matrices: f_int = K y.
class LinearSystem : public StructuralSystem {
 public:
  LinearSystem(SparseMatrix mass, SparseMatrix damping, SparseMatrix stiffness, SparseMatrix added_mass = {});
  const SparseMatrix& mass() const override { return mass_; }
  const SparseMatrix& damping() const override { return damping_; }
  const SparseMatrix& stiffness() const override { return stiffness_; }
  bool nonlinear() const override { return false; }

 private:
  SparseMatrix mass_, damping_, stiffness_;
};

// A BeamModel reduced to its free dofs by the constraint basis T (full = T free).
// Damping: C = alpha1 M + alpha2 K (reference stiffness) for linear bodies; for corotational
// bodies C = alpha1 M and their alpha2 part is g = T^T B(y)^T alpha2 D edot, edot the rates of the
// elements' local deformations (corotational_damping; in a step, their Newmark rates over the
// step), so a rigid rotation is not damped.
// The added mass is T^T M_a T: supports remove its blocked rows and columns like M's.
class BeamSystem : public StructuralSystem {
 public:
  explicit BeamSystem(const BeamModel& model);
  const SparseMatrix& mass() const override { return mass_; }
  const SparseMatrix& damping() const override { return damping_; }
  const SparseMatrix& stiffness() const override { return stiffness_; }
  bool nonlinear() const override { return model_.nonlinear(); }
  InternalForce internal_force(const Eigen::VectorXd& y, bool with_tangent) const override;
  bool has_deformational_damping() const override { return deformational_damping_; }
  Eigen::VectorXd deformation_rate_offsets(const Eigen::VectorXd& y, const Eigen::VectorXd& v, const Eigen::VectorXd* a,
                                           double a1, double a4, double a5) const override;
  Eigen::VectorXd deformational_damping(const Eigen::VectorXd& y, const Eigen::VectorXd& offsets, double rate,
                                        SparseMatrix* tangent) const override;

  const BeamModel& model() const { return model_; }
  const SparseMatrix& basis() const { return basis_; }
  Eigen::VectorXd expand(const Eigen::VectorXd& free) const { return basis_ * free; }
  Eigen::VectorXd restrict(const Eigen::VectorXd& full) const { return basis_.transpose() * full; }

 private:
  const BeamModel& model_;
  SparseMatrix basis_;
  SparseMatrix mass_, damping_, stiffness_;
  // The reduced tangent T^T K_t T is assembled straight into the pattern of the reduced
  // stiffness (every element contributes a full 6 x 6 block to both): entry (i, j) of
  // element e adds weight * K_e(i, j) to value slot [36 e + 6 j + i] (-1: a blocked dof).
  std::vector<int> tangent_slot_;
  std::vector<double> tangent_weight_;
  bool deformational_damping_ = false;

  // A zeroed matrix in the pattern of stiffness_, and a sink adding element blocks into it.
  ElementTangentSink tangent_sink(SparseMatrix& tangent) const;
};

}  // namespace mpsfem::structure
