// Free-surface detection of the fluid particles: the neighbour-asymmetry vector F of paper eq. 9 combined with
// the number density, and the Dirichlet pressure the surface particles then get. Solid particles are never on the
// free surface (wall_condition.hpp gives them their pressure).
#pragma once

#include "mpsfem/fluid/cell_list.hpp"

namespace mpsfem::fluid {

// A fluid particle is on the surface when n < density_alone n0, or when n < beta n0 or |F| > alpha |F|0; a particle
// that only its number density would mark (density_alone n0 <= n < beta n0, |F| <= alpha |F|0) only where F over the
// Laplacian radius also exceeds void_asymmetry of its flat-surface value: a void within reach, not a sparse patch
// inside the water (CASE.md, ninth pass).
struct FreeSurfaceThresholds {
  double asymmetry = 0.9;      // alpha
  double density = 0.97;       // beta
  double density_alone = 0.8;
  double void_asymmetry = 0.2;
};

struct FreeSurfaceModel {
  double re;                  // number-density radius
  double n0;                  // lattice number density for re
  double asymmetry0;          // |F|0
  FreeSurfaceThresholds thresholds;
  double re_wide = 0.0;          // the Laplacian radius, for thresholds.void_asymmetry
  double n0_wide = 0.0;          // its lattice number density
  double asymmetry0_wide = 0.0;  // its |F|0
};

// Sets particles.free_surface of the fluid particles (kOnSurface or 0). Needs particles.number_density of this step.
void detect_free_surface(Particles& particles, const NeighbourList& neighbours, const FreeSurfaceModel& model);

// The Dirichlet value of the pressure Poisson equation, written into particles.pressure of every free-surface
// fluid particle. The centre of a surface particle lies about half a spacing below the surface it stands for, so it
// gets rho |g| depth (depth = 0 gives the paper's p = 0). That matters for stability, not just accuracy: with p = 0
// the surface particles push on nothing, so a surface particle sitting on the one beneath it has no sideways
// restoring force and slides off (see CASE.md); with a positive surface pressure its surface neighbours hold it.
void assign_surface_pressure(Particles& particles, double pressure);

}  // namespace mpsfem::fluid
