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
  double contact;        // a solid particle with a fluid particle it sees this close is in the water
  double behind;         // a solid particle this far behind a wet face particle is wet with it
};

// Facing unit vector of every solid particle (zero for fluid particles and deep solid ones), and
// particles.free_surface of the solid ones: kDryWall where no fluid is seen within re_wet, else 0. Dry solid
// particles get p = 0 and take no part in any stencil.
void mark_wall_condition(Particles& particles, const NeighbourList& neighbours, const WallConditionModel& model,
                         std::vector<Vec2>& facing);

// Whether fluid particle f and solid particle s see each other.
inline bool sees(const std::vector<Vec2>& facing, const Particles& particles, int fluid, int solid) {
  return facing[solid].dot(particles.position[fluid] - particles.position[solid]) >= 0.0;
}

// Whether the pair (i, j) is in the pressure stencils (the Poisson equation, the divergence of its source and the
// pressure gradient): fluid with fluid, fluid with the wet solid particles it sees; never solid with solid, never
// a dry solid. Every stencil asks this one question, so the pressure system stays symmetric.
inline bool in_pressure_stencil(const Particles& p, const std::vector<Vec2>& facing, int i, int j) {
  const bool fluid_i = p.kind[i] == Kind::Fluid, fluid_j = p.kind[j] == Kind::Fluid;
  if (fluid_i && fluid_j) return true;
  if (!fluid_i && !fluid_j) return false;
  const int solid = fluid_i ? j : i;
  return !is_dry_wall(p.free_surface, solid) && sees(facing, p, fluid_i ? i : j, solid);
}

}  // namespace mpsfem::fluid
