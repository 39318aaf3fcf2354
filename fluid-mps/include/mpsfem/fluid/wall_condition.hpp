// The wall condition (METHOD.md, "Walls and bodies"): every solid particle (wall and dummy) whose fluid it can see
// is a ghost of the fluid. Its pressure is an unknown of the pressure Poisson equation whose row is the fluid's
// pressure carried to it along the hydrostatic gradient (after Adami, Hu & Adams 2012),
//   sum_f L_sf (p_s - p_f - rho g . (r_s - r_f)) = 0,   L the Laplacian weight,
// so it never depends on the fluid next to it being dense, and it is never a free-surface particle.
//
// Which fluid a solid particle sees: the fluid in front of it. Its facing direction is the asymmetry of the solid
// particles of its own body (or of the tank) around it, sum_k (r_s - r_k) w / r, which points out of the solid at
// a face; fluid behind that face (the wet side of a thin plate, seen from its dry face) is not seen, so the two
// faces of a plate do not take one pressure and cancel the load. Only its own body counts, so a plate resting on
// the tank's wall still has a dry face. Deep inside a solid the asymmetry vanishes and the particle sees all around.
#pragma once

#include "mpsfem/fluid/cell_list.hpp"

#include <vector>

namespace mpsfem::fluid {

struct WallConditionModel {
  double re_facing;      // radius of the facing direction (the number-density radius)
  double re_wet;         // a solid particle with no fluid it sees within this radius is dry (the Laplacian radius)
  double facing_floor;   // |asymmetry| below this (in the units of the sum above) is no direction
};

// Facing unit vector of every solid particle (zero for fluid particles and deep solid ones), and
// particles.free_surface of the solid ones: kDryWall where no fluid is seen within re_wet, else 0. Dry solid
// particles get p = 0 and take no part in any stencil.
void mark_wall_condition(Particles& particles, const NeighbourList& neighbours, const WallConditionModel& model,
                         std::vector<Vec2>& facing);

// Whether fluid particle f and solid particle s see each other (both stencils ask the same question, so the
// pressure system stays symmetric).
inline bool sees(const std::vector<Vec2>& facing, const Particles& particles, int fluid, int solid) {
  return facing[solid].dot(particles.position[fluid] - particles.position[solid]) >= 0.0;
}

}  // namespace mpsfem::fluid
