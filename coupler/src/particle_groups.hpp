// The particle-group mapping of the paper's section 2.4 (after Hwang et al. 2016):
// each interface point belongs to the group of one beam node; the group moves with
// its node's translation and rotation, and the node carries the group's resultant
// force and moment. Forces and moments are conserved exactly, by construction.
#pragma once

#include "interface_state.hpp"

namespace mpsfem::coupler {

class ParticleGroups {
 public:
  // Each point joins the node of its own body nearest to it along the beam: the
  // closest segment of the body's node polyline, then the closer end of that segment.
  ParticleGroups(const InterfacePoints& points, const StructureNodes& nodes);

  int node_of(std::size_t point) const { return node_of_[point]; }
  const std::vector<int>& node_of_points() const { return node_of_; }

  // Rigid motion of every group from its node's (u, v, theta) and rates.
  PointMotion motion(const NodalField& displacement, const NodalField& velocity) const;

  // Nodal (Fx, Fy, Mz) from point pressures: F_j = -p_j A_j n_j on the points in their
  // current place, M = sum (x_j - x_node) x F_j about the displaced node.
  NodalField loads(const std::vector<double>& pressure, const PointMotion& where, const NodalField& displacement) const;

 private:
  InterfacePoints points_;
  StructureNodes nodes_;
  std::vector<int> node_of_;
};

}  // namespace mpsfem::coupler
