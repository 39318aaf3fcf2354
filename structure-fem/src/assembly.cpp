#include "mpsfem/structure/assembly.hpp"

#include <algorithm>
#include <array>
#include <vector>

namespace mpsfem::structure {

namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

std::array<int, 6> element_dofs(const BeamElement& e) {
  std::array<int, 6> dofs{};
  for (int n = 0; n < 2; ++n)
    for (int k = 0; k < kDofsPerNode; ++k) dofs[kDofsPerNode * n + k] = kDofsPerNode * e.nodes[n] + k;
  return dofs;
}

void scatter(Triplets& triplets, const std::array<int, 6>& dofs, const Matrix6& local) {
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) triplets.emplace_back(dofs[i], dofs[j], local(i, j));
}

SparseMatrix from_triplets(int size, const Triplets& triplets) {
  SparseMatrix m(size, size);
  m.setFromTriplets(triplets.begin(), triplets.end());
  return m;
}

Vector6 gather(const Eigen::VectorXd& y, const std::array<int, 6>& dofs) {
  Vector6 d;
  for (int i = 0; i < 6; ++i) d[i] = y[dofs[i]];
  return d;
}

}  // namespace

LinearMatrices assemble_linear(const BeamModel& model) {
  Triplets k, m, c;
  for (const BeamElement& e : model.elements) {
    const auto dofs = element_dofs(e);
    const Matrix6 ke = linear_stiffness(e.section, e.geometry);
    const Matrix6 me = consistent_mass(e.section, e.geometry);
    const RayleighCoefficients& rayleigh = model.bodies[e.body].damping;
    scatter(k, dofs, ke);
    scatter(m, dofs, me);
    // A corotational body's alpha2 part acts on its deformation rates (assemble_deformational_damping).
    if (model.bodies[e.body].nonlinear)
      scatter(c, dofs, rayleigh.mass * me);
    else
      scatter(c, dofs, rayleigh.mass * me + rayleigh.stiffness * ke);
  }
  const int n = model.dof_count();
  return {from_triplets(n, k), from_triplets(n, m), from_triplets(n, c)};
}

SparseMatrix assemble_added_mass(const BeamModel& model) {
  const int n = model.dof_count();
  if (!model.has_added_mass()) return SparseMatrix(n, n);
  Triplets m;
  for (const BeamElement& e : model.elements) {
    const BodySpec& body = model.bodies[e.body];
    Eigen::Matrix2d projection = Eigen::Matrix2d::Zero();
    switch (body.added_mass_direction) {
      case AddedMassDirection::Normal: {
        const Eigen::Vector2d axis = (e.geometry.end - e.geometry.start).normalized();
        const Eigen::Vector2d normal(-axis.y(), axis.x());
        projection = normal * normal.transpose();
        break;
      }
      case AddedMassDirection::All: projection.setIdentity(); break;
      case AddedMassDirection::X: projection(0, 0) = 1.0; break;
      case AddedMassDirection::Y: projection(1, 1) = 1.0; break;
    }
    scatter(m, element_dofs(e), projected_mass(body.added_mass, projection, e.geometry));
  }
  return from_triplets(n, m);
}

InternalForce assemble_internal_force(const BeamModel& model, const Eigen::VectorXd& y,
                                      const ElementTangentSink& element_tangent) {
  InternalForce out;
  out.force = Eigen::VectorXd::Zero(model.dof_count());
  for (std::size_t index = 0; index < model.elements.size(); ++index) {
    const BeamElement& e = model.elements[index];
    const auto dofs = element_dofs(e);
    const Vector6 d = gather(y, dofs);
    Vector6 fe;
    Matrix6 ke;
    if (model.bodies[e.body].nonlinear) {
      const CorotationalResponse r = corotational_response(e.section, e.geometry, d);
      fe = r.internal_force;
      ke = r.tangent;
      out.strain_energy += r.strain_energy;
    } else {
      ke = linear_stiffness(e.section, e.geometry);
      fe = ke * d;
      out.strain_energy += 0.5 * d.dot(fe);
    }
    for (int i = 0; i < 6; ++i) out.force[dofs[i]] += fe[i];
    if (element_tangent) element_tangent(index, ke);
  }
  return out;
}

namespace {
bool deformationally_damped(const BeamModel& model, const BeamElement& e) {
  const BodySpec& body = model.bodies[e.body];
  return body.nonlinear && body.damping.stiffness != 0.0;
}
}  // namespace

Eigen::VectorXd deformation_rate_offsets(const BeamModel& model, const DeformationRateStart& start) {
  Eigen::VectorXd offsets = Eigen::VectorXd::Zero(3 * static_cast<Eigen::Index>(model.elements.size()));
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.dof_count());
  const Eigen::VectorXd& acceleration = start.acceleration ? *start.acceleration : zero;
  for (std::size_t index = 0; index < model.elements.size(); ++index) {
    const BeamElement& e = model.elements[index];
    if (!deformationally_damped(model, e)) continue;
    const auto dofs = element_dofs(e);
    const CorotationalDeformation n = corotational_deformation(e.geometry, gather(start.displacement, dofs),
                                                               gather(start.velocity, dofs), gather(acceleration, dofs));
    offsets.segment<3>(3 * index) = -(start.a1 * n.deformation + start.a4 * n.rate + start.a5 * n.acceleration);
  }
  return offsets;
}

Eigen::VectorXd assemble_deformational_damping(const BeamModel& model, const Eigen::VectorXd& y,
                                               const Eigen::VectorXd& offsets, double rate,
                                               const ElementTangentSink& element_tangent) {
  Eigen::VectorXd force = Eigen::VectorXd::Zero(model.dof_count());
  for (std::size_t index = 0; index < model.elements.size(); ++index) {
    const BeamElement& e = model.elements[index];
    if (!deformationally_damped(model, e)) continue;
    const auto dofs = element_dofs(e);
    const CorotationalDamping r = corotational_damping(e.section, e.geometry, gather(y, dofs),
                                                       offsets.segment<3>(3 * index), rate,
                                                       model.bodies[e.body].damping.stiffness);
    for (int i = 0; i < 6; ++i) force[dofs[i]] += r.force[i];
    if (element_tangent) element_tangent(index, r.tangent);
  }
  return force;
}

bool has_deformational_damping(const BeamModel& model) {
  return std::any_of(model.bodies.begin(), model.bodies.end(),
                     [](const BodySpec& b) { return b.nonlinear && b.damping.stiffness != 0.0; });
}

InternalForce assemble_internal_force(const BeamModel& model, const Eigen::VectorXd& y, bool with_tangent) {
  Triplets tangent;
  ElementTangentSink sink;
  if (with_tangent)
    sink = [&](std::size_t index, const Matrix6& ke) { scatter(tangent, element_dofs(model.elements[index]), ke); };
  InternalForce out = assemble_internal_force(model, y, sink);
  if (with_tangent) out.tangent = from_triplets(model.dof_count(), tangent);
  return out;
}

SparseMatrix constraint_basis(const BeamModel& model) {
  // blocked[dof]: eliminated; roller[node]: its u, v replaced by one tangential column.
  std::vector<bool> blocked(model.dof_count(), false);
  std::vector<const NodeSupport*> roller(model.node_count(), nullptr);
  for (const NodeSupport& s : model.supports) {
    const int base = kDofsPerNode * s.node;
    switch (s.type) {
      case Support::Clamped: blocked[base + 2] = true; [[fallthrough]];
      case Support::Pinned: blocked[base] = blocked[base + 1] = true; break;
      case Support::Roller: roller[s.node] = &s; break;
      case Support::Free: break;
    }
  }
  Triplets columns;
  int free = 0;
  for (int node = 0; node < model.node_count(); ++node) {
    const int base = kDofsPerNode * node;
    if (roller[node] && !blocked[base]) {
      const Eigen::Vector2d& n = roller[node]->roller_normal;
      columns.emplace_back(base, free, -n.y());
      columns.emplace_back(base + 1, free, n.x());
      ++free;
      if (!blocked[base + 2]) columns.emplace_back(base + 2, free++, 1.0);
      continue;
    }
    for (int k = 0; k < kDofsPerNode; ++k)
      if (!blocked[base + k]) columns.emplace_back(base + k, free++, 1.0);
  }
  SparseMatrix basis(model.dof_count(), free);
  basis.setFromTriplets(columns.begin(), columns.end());
  return basis;
}

Eigen::VectorXd uniform_line_load(const BeamModel& model, int body, const Eigen::Vector2d& q) {
  // A uniform load lies in the Hermite/linear interpolation space as a rigid translation,
  // so its consistent load integral(N^T q) equals the unit-density mass matrix times
  // that translation (moments q_t L^2 / 12 at the element ends included).
  Eigen::VectorXd load = Eigen::VectorXd::Zero(model.dof_count());
  Vector6 translation;
  translation << q.x(), q.y(), 0.0, q.x(), q.y(), 0.0;
  for (const BeamElement& e : model.elements) {
    if (body >= 0 && e.body != body) continue;
    BeamSection unit_density = e.section;
    unit_density.rhoA = 1.0;
    const Vector6 fe = consistent_mass(unit_density, e.geometry) * translation;
    const auto dofs = element_dofs(e);
    for (int i = 0; i < 6; ++i) load[dofs[i]] += fe[i];
  }
  return load;
}

Eigen::VectorXd gravity_load(const BeamModel& model, const Eigen::Vector2d& gravity) {
  Eigen::VectorXd load = Eigen::VectorXd::Zero(model.dof_count());
  for (int b = 0; b < static_cast<int>(model.bodies.size()); ++b)
    load += uniform_line_load(model, b, section_of(model.bodies[b]).rhoA * gravity);
  return load;
}

}  // namespace mpsfem::structure
