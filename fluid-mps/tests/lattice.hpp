// Test helpers: particle sets on the ideal square lattice.
#pragma once

#include "mpsfem/fluid/cell_list.hpp"
#include "mpsfem/fluid/particles.hpp"

namespace mpsfem::fluid::testing {

// Fluid particles at (i l0, j l0) for |i|, |j| <= half_width; the centre particle has index centre_index().
struct Lattice {
  Particles particles;
  CellList cells;
  NeighbourList neighbours;
  int half_width;

  Lattice(double spacing, int half_width_in_spacings, double near_radius, double far_radius)
      : half_width(half_width_in_spacings) {
    for (int j = -half_width; j <= half_width; ++j)
      for (int i = -half_width; i <= half_width; ++i) particles.add({i * spacing, j * spacing}, Kind::Fluid);
    cells.build(particles.position, search_cell_size(far_radius));
    neighbours.build(particles.position, cells, near_radius, far_radius);
  }
  int centre_index() const {
    const int side = 2 * half_width + 1;
    return half_width * side + half_width;
  }
};

}  // namespace mpsfem::fluid::testing
