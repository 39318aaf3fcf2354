// Initial particle sets on the square lattice of spacing l0: water rectangles, tank walls
// and straight plates, each solid with one wall layer and two dummy layers behind it.
#pragma once

#include "mpsfem/fluid/particles.hpp"

namespace mpsfem::fluid {

struct Rectangle {
  Vec2 lower;
  Vec2 upper;
};

// A straight plate: centre line start -> end and thickness across it.
struct Plate {
  Vec2 start;
  Vec2 end;
  double thickness;
};

// Fluid particles at ((i + 1/2) l0, (j + 1/2) l0) inside the block: each particle stands
// for the l0 x l0 square around it, so the block's edges are the water's edges.
void add_water_block(Particles& particles, const Rectangle& block, double spacing);

// Bottom, left and right walls of the open tank [0, width] x [0, height] (inner faces),
// corners included. bottom_extension_left > 0 (a piston wavemaker, see wavemaker.hpp): the bottom
// wall and its dummies reach that much further left than the left wall (whole spacings, rounded
// up), so the left wall, which starts at the first row above the bottom wall, can slide over it
// as a paddle without opening a gap or overlapping the bottom at the corner.
void add_tank_walls(Particles& particles, double width, double height, double spacing,
                    double bottom_extension_left = 0.0);

// Wall particles on the plate's surface (sides and ends), dummies inside (at most two
// layers deep). The lattice is stretched slightly so the plate's ends and faces are exact.
void add_plate(Particles& particles, const Plate& plate, double spacing, int body);

// Outward unit normal of the plate surface nearest to `at` (for wall particles of a plate).
Vec2 plate_surface_normal(const Plate& plate, const Vec2& at);

// Removes non-body particles (water, tank walls) closer than half a spacing to the
// plate's outline or inside it, so the plate does not overlap them.
void clear_plate_region(Particles& particles, const Plate& plate, double spacing);

}  // namespace mpsfem::fluid
