#include "particle_groups.hpp"

#include <Eigen/Geometry>
#include <limits>
#include <stdexcept>
#include <string>

namespace mpsfem::coupler {

namespace {

Vec2 rotate(double theta, const Vec2& r) { return Eigen::Rotation2Dd(theta) * r; }

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

ParticleGroups::ParticleGroups(const InterfacePoints& points, const StructureNodes& nodes)
    : points_(points), nodes_(nodes), node_of_(points.size(), -1) {
  for (std::size_t j = 0; j < points.size(); ++j) {
    double best = std::numeric_limits<double>::infinity();
    int previous = -1;  // the body's previous node, so segments join consecutive nodes of one body
    for (std::size_t a = 0; a < nodes.size(); ++a) {
      if (nodes.body[a] != points.body[j]) continue;
      const Vec2& x = points.position[j];
      if (previous < 0) {  // a body with a single node, or its first node
        const double d = (x - nodes.position[a]).norm();
        if (d < best) best = d, node_of_[j] = static_cast<int>(a);
      } else {
        const Vec2 p = nodes.position[static_cast<std::size_t>(previous)], q = nodes.position[a];
        const double t = std::clamp((x - p).dot(q - p) / std::max((q - p).squaredNorm(), 1e-300), 0.0, 1.0);
        const double d = (x - (p + t * (q - p))).norm();
        if (d < best) best = d, node_of_[j] = t < 0.5 ? previous : static_cast<int>(a);
      }
      previous = static_cast<int>(a);
    }
    if (node_of_[j] < 0)
      throw std::invalid_argument("interface point " + std::to_string(j) + " belongs to body " +
                                  std::to_string(points.body[j]) + ", which has no structure nodes");
  }
}

PointMotion ParticleGroups::motion(const NodalField& displacement, const NodalField& velocity) const {
  PointMotion out;
  out.position.resize(points_.size());
  out.velocity.resize(points_.size());
  out.normal.resize(points_.size());
  for (std::size_t j = 0; j < points_.size(); ++j) {
    const auto a = static_cast<Eigen::Index>(node_of_[j]);
    const double theta = displacement(a, 2), omega = velocity(a, 2);
    const Vec2 arm = rotate(theta, points_.position[j] - nodes_.position[static_cast<std::size_t>(a)]);
    out.position[j] = nodes_.position[static_cast<std::size_t>(a)] + Vec2(displacement(a, 0), displacement(a, 1)) + arm;
    out.velocity[j] = Vec2(velocity(a, 0), velocity(a, 1)) + omega * Vec2(-arm.y(), arm.x());
    out.normal[j] = rotate(theta, points_.normal[j]);
  }
  return out;
}

NodalField ParticleGroups::loads(const std::vector<double>& pressure, const PointMotion& where,
                                 const NodalField& displacement) const {
  NodalField out = NodalField::Zero(static_cast<Eigen::Index>(nodes_.size()), 3);
  for (std::size_t j = 0; j < points_.size(); ++j) {
    const auto a = static_cast<Eigen::Index>(node_of_[j]);
    const Vec2 force = -pressure[j] * points_.area[j] * where.normal[j];
    const Vec2 node = nodes_.position[static_cast<std::size_t>(a)] + Vec2(displacement(a, 0), displacement(a, 1));
    out(a, 0) += force.x();
    out(a, 1) += force.y();
    out(a, 2) += cross(where.position[j] - node, force);
  }
  return out;
}

}  // namespace mpsfem::coupler
