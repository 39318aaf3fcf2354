#include "mpsfem/structure/system.hpp"

#include <algorithm>
#include <stdexcept>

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

Eigen::VectorXd StructuralSystem::deformation_rate_offsets(const Eigen::VectorXd&, const Eigen::VectorXd&,
                                                           const Eigen::VectorXd*, double, double, double) const {
  return {};
}

Eigen::VectorXd StructuralSystem::deformational_damping(const Eigen::VectorXd&, const Eigen::VectorXd&, double,
                                                        SparseMatrix* tangent) const {
  if (tangent) *tangent = SparseMatrix(size(), size());
  return Eigen::VectorXd::Zero(size());
}

LinearSystem::LinearSystem(SparseMatrix mass, SparseMatrix damping, SparseMatrix stiffness, SparseMatrix added_mass)
    : mass_(std::move(mass)), damping_(std::move(damping)), stiffness_(std::move(stiffness)) {
  if (added_mass.size() == 0) added_mass.resize(mass_.rows(), mass_.cols());
  if (added_mass.rows() != mass_.rows() || added_mass.cols() != mass_.cols())
    throw std::invalid_argument("LinearSystem: added mass and mass differ in size");
  added_mass_ = std::move(added_mass);
}

BeamSystem::BeamSystem(const BeamModel& model) : model_(model), basis_(constraint_basis(model)) {
  const LinearMatrices full = assemble_linear(model);
  mass_ = reduced(basis_, full.mass);
  damping_ = reduced(basis_, full.damping);
  stiffness_ = reduced(basis_, full.stiffness);
  added_mass_ = model_.has_added_mass() ? reduced(basis_, assemble_added_mass(model_))
                                        : SparseMatrix(basis_.cols(), basis_.cols());
  if (!model_.nonlinear()) return;
  deformational_damping_ = structure::has_deformational_damping(model_);

  // Each full dof is blocked or the multiple weight * (one free column) of the basis.
  const SparseMatrix& T = basis_;
  std::vector<int> column(model_.dof_count(), -1);
  std::vector<double> weight(model_.dof_count(), 0.0);
  for (int c = 0; c < T.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(T, c); it; ++it) {
      if (column[it.row()] >= 0) throw std::logic_error("BeamSystem: a dof in two basis columns");
      column[it.row()] = c;
      weight[it.row()] = it.value();
    }
  const auto slot_of = [&](int row, int col) {
    const int* begin = stiffness_.innerIndexPtr() + stiffness_.outerIndexPtr()[col];
    const int* end = stiffness_.innerIndexPtr() + stiffness_.outerIndexPtr()[col + 1];
    const int* at = std::lower_bound(begin, end, row);
    if (at == end || *at != row) throw std::logic_error("BeamSystem: element entry outside the stiffness pattern");
    return static_cast<int>(at - stiffness_.innerIndexPtr());
  };
  tangent_slot_.assign(36 * model_.elements.size(), -1);
  tangent_weight_.assign(36 * model_.elements.size(), 0.0);
  for (std::size_t e = 0; e < model_.elements.size(); ++e)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 6; ++i) {
        const int di = kDofsPerNode * model_.elements[e].nodes[i / kDofsPerNode] + i % kDofsPerNode;
        const int dj = kDofsPerNode * model_.elements[e].nodes[j / kDofsPerNode] + j % kDofsPerNode;
        if (column[di] < 0 || column[dj] < 0) continue;
        tangent_slot_[36 * e + 6 * j + i] = slot_of(column[di], column[dj]);
        tangent_weight_[36 * e + 6 * j + i] = weight[di] * weight[dj];
      }
}

ElementTangentSink BeamSystem::tangent_sink(SparseMatrix& tangent) const {
  tangent = stiffness_;
  tangent.coeffs().setZero();
  double* values = tangent.valuePtr();
  return [this, values](std::size_t e, const Matrix6& ke) {
    const int* slot = tangent_slot_.data() + 36 * e;
    const double* weight = tangent_weight_.data() + 36 * e;
    for (int k = 0; k < 36; ++k)
      if (slot[k] >= 0) values[slot[k]] += weight[k] * ke.data()[k];
  };
}

InternalForce BeamSystem::internal_force(const Eigen::VectorXd& y, bool with_tangent) const {
  if (!nonlinear()) return StructuralSystem::internal_force(y, with_tangent);
  InternalForce out;
  ElementTangentSink sink;
  if (with_tangent) sink = tangent_sink(out.tangent);
  const InternalForce full = assemble_internal_force(model_, expand(y), sink);
  out.force = restrict(full.force);
  out.strain_energy = full.strain_energy;
  return out;
}

Eigen::VectorXd BeamSystem::deformation_rate_offsets(const Eigen::VectorXd& y, const Eigen::VectorXd& v,
                                                     const Eigen::VectorXd* a, double a1, double a4, double a5) const {
  if (!deformational_damping_) return StructuralSystem::deformation_rate_offsets(y, v, a, a1, a4, a5);
  const Eigen::VectorXd full_a = a ? expand(*a) : Eigen::VectorXd();
  return structure::deformation_rate_offsets(model_, {expand(y), expand(v), a ? &full_a : nullptr, a1, a4, a5});
}

Eigen::VectorXd BeamSystem::deformational_damping(const Eigen::VectorXd& y, const Eigen::VectorXd& offsets,
                                                  double rate, SparseMatrix* tangent) const {
  if (!deformational_damping_) return StructuralSystem::deformational_damping(y, offsets, rate, tangent);
  ElementTangentSink sink;
  if (tangent) sink = tangent_sink(*tangent);
  return restrict(assemble_deformational_damping(model_, expand(y), offsets, rate, sink));
}

}  // namespace mpsfem::structure
