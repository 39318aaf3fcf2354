#include "added_mass_relaxation.hpp"

#include <stdexcept>

namespace mpsfem::coupler {

AddedMassRelaxation::AddedMassRelaxation(const StructureNodes& nodes, const std::vector<std::string>& bodies,
                                         const std::vector<BodyMass>& masses, double added_mass)
    : body_ratio_(bodies.size(), 1.0), ratio_(nodes.size(), 1.0), normal_(nodes.size(), Vec2::Zero()) {
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    double mass = -1.0;
    for (const BodyMass& m : masses)
      if (m.name == bodies[b]) mass = m.mass_per_area;
    if (mass <= 0.0)
      throw std::runtime_error("[coupling.implicit] added_mass: the structure's body '" + bodies[b] +
                               "' is no flexible body of the case with a thickness and a material density");
    body_ratio_[b] = mass / (mass + added_mass);
    // The body's axis from its first node to its last (protocol/SPEC.md: a body's nodes from its start to its end).
    std::vector<std::size_t> own;
    for (std::size_t i = 0; i < nodes.size(); ++i)
      if (nodes.body[i] == static_cast<int>(b)) own.push_back(i);
    if (own.size() < 2) continue;
    const Vec2 axis = (nodes.position[own.back()] - nodes.position[own.front()]).normalized();
    for (std::size_t i : own) {
      ratio_[i] = body_ratio_[b];
      normal_[i] = Vec2(-axis.y(), axis.x());
    }
  }
}

Eigen::VectorXd AddedMassRelaxation::apply(const Eigen::VectorXd& residual) const {
  Eigen::VectorXd out = residual;
  const auto nodes = static_cast<Eigen::Index>(ratio_.size());
  for (Eigen::Index half = 0; half < 2; ++half)
    for (Eigen::Index i = 0; i < nodes; ++i) {
      const Eigen::Index at = 3 * (half * nodes + i);
      const double w = ratio_[static_cast<std::size_t>(i)];
      const Vec2& n = normal_[static_cast<std::size_t>(i)];
      const Vec2 t = residual.segment<2>(at);
      out.segment<2>(at) = t - (1.0 - w) * n.dot(t) * n;
      out(at + 2) = w * residual(at + 2);
    }
  return out;
}

}  // namespace mpsfem::coupler
