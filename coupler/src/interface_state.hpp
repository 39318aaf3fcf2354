// Plain data the coupler moves between the two sides.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace mpsfem::coupler {

using Vec2 = Eigen::Vector2d;

// The fluid's interface: every structure particle of a flexible body.
struct InterfacePoints {
  std::vector<Vec2> position;  // reference position [m]
  std::vector<Vec2> normal;    // outward unit normal (into the fluid); zero for dummy particles
  std::vector<double> area;    // [m^2 per m depth]; zero for particles that carry no load
  std::vector<int> body;       // index into the structure's body list
  std::size_t size() const { return position.size(); }
};

struct StructureNodes {
  std::vector<Vec2> position;  // reference position [m]
  std::vector<int> body;       // index into the structure's body list
  std::size_t size() const { return position.size(); }
};

// Nodal (u, v, theta) and their rates, one row per node.
using NodalField = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct NodalState {
  NodalField displacement, velocity, acceleration;
};

// Where the interface points are and how fast they move.
struct PointMotion {
  std::vector<Vec2> position, velocity, normal;
};

}  // namespace mpsfem::coupler
