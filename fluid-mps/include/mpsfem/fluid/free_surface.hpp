// Free-surface detection: the neighbour-asymmetry vector F of paper eq. 9 combined with
// the number density, and the Dirichlet pressure the surface particles then get.
#pragma once

#include "mpsfem/fluid/cell_list.hpp"

namespace mpsfem::fluid {

struct FreeSurfaceThresholds {
  double asymmetry = 0.9;      // alpha: |F| > alpha |F|0 marks a surface particle ...
  double density = 0.97;       // ... when also n < beta n0 (beta = density)
  double density_alone = 0.8;  // n below this fraction of n0 is a surface particle whatever F says
  // false: n < beta n0 AND |F| > alpha |F|0; true (default): n < beta n0 OR |F| > alpha |F|0. With AND, a surface
  // particle pressed a little into the row below (n > density_alone n0, |F| < alpha |F|0) turns into an unknown whose
  // low n gives it a suction of several kPa from the density source; OR keeps it on the surface (see CASE.md).
  bool either = true;
  // > 0: with `either`, a particle that only its number density would mark (density_alone n0 <= n < beta n0 and
  // |F| <= alpha |F|0) is a surface particle only where F over the Laplacian radius also exceeds this fraction of
  // its flat-surface value, i.e. where there is a void within reach, not just a sparse patch inside the water.
  // 0 (default): the number density alone decides, as the paper's test does.
  double void_asymmetry = 0.0;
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

// Sets particles.free_surface for fluid and wall particles (never for dummies, which are
// not unknowns). Needs particles.number_density of this step.
void detect_free_surface(Particles& particles, const NeighbourList& neighbours, const FreeSurfaceModel& model);

// The Dirichlet value of the pressure Poisson equation, written into particles.pressure of every free-surface
// particle. The centre of a surface particle lies about half a spacing below the surface it stands for, so it gets
// rho |g| depth (depth = 0 gives the paper's p = 0). That matters for stability, not just accuracy: with p = 0 the
// surface particles push on nothing, so a surface particle sitting on the one beneath it has no sideways restoring
// force and slides off (see CASE.md); with a positive surface pressure its surface neighbours hold it in place.
// A wall particle on the surface gets the same value when water reaches its height (a fluid neighbour within
// 1.5 spacings not lower than half a spacing beneath it) and 0 when it is dry wall above the water, which must not
// push the water away from the wall. A wall particle with no fluid within 1.5 spacings at all is marked kDryWall
// (p = 0, left out of the stencils; see particles.hpp), whatever its number density.
struct SurfacePressureModel {
  double pressure;  // rho |g| depth, Pa
  Vec2 up;          // -g / |g|
  double spacing;
};
void assign_surface_pressure(Particles& particles, const NeighbourList& neighbours, const SurfacePressureModel& model);

}  // namespace mpsfem::fluid
