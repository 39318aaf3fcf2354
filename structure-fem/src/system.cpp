#include "mpsfem/structure/system.hpp"

namespace mpsfem::structure {

namespace {

SparseMatrix reduced(const SparseMatrix& basis, const SparseMatrix& full) {
  return SparseMatrix(basis.transpose() * full * basis);
}

}  // namespace

InternalForce StructuralSystem::internal_force(const Eigen::VectorXd& y, bool with_tangent) const {
  InternalForce out;
  out.force = stiffness() * y;
  out.strain_energy = 0.5 * y.dot(out.force);
  if (with_tangent) out.tangent = stiffness();
  return out;
}

LinearSystem::LinearSystem(SparseMatrix mass, SparseMatrix damping, SparseMatrix stiffness)
    : mass_(std::move(mass)), damping_(std::move(damping)), stiffness_(std::move(stiffness)) {}

BeamSystem::BeamSystem(const BeamModel& model) : model_(model), basis_(constraint_basis(model)) {
  const LinearMatrices full = assemble_linear(model);
  mass_ = reduced(basis_, full.mass);
  damping_ = reduced(basis_, full.damping);
  stiffness_ = reduced(basis_, full.stiffness);
}

InternalForce BeamSystem::internal_force(const Eigen::VectorXd& y, bool with_tangent) const {
  if (!nonlinear()) return StructuralSystem::internal_force(y, with_tangent);
  InternalForce full = assemble_internal_force(model_, expand(y), with_tangent);
  InternalForce out;
  out.force = restrict(full.force);
  out.strain_energy = full.strain_energy;
  if (with_tangent) out.tangent = reduced(basis_, full.tangent);
  return out;
}

}  // namespace mpsfem::structure
