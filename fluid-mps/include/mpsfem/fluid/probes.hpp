// Measurements at fixed places: pressure at a point, water level at a vertical line, surge front along a floor.
#pragma once

#include "mpsfem/fluid/particles.hpp"

#include <string>

namespace mpsfem::fluid {

struct Probe {
  enum class Type { Pressure, Level, Front };
  std::string name;
  Type type = Type::Pressure;
  Vec2 at = Vec2::Zero();  // a level gauge uses at.x() only, a front gauge at.y() only
};

// Pressure: kernel-weighted (radius re) average over the fluid and wall particles near the
// point, 0 where there are none (dry). Level: top edge (centre + l0/2) of the highest fluid
// particle within one spacing of the gauge line, 0 where there is none. Front: right edge (centre + l0/2) of the
// rightmost fluid particle whose centre lies less than one spacing above the floor line y = at.y() (what runs along
// the floor, not the spray above it), 0 where there is none.
double measure(const Probe& probe, const Particles& particles, double spacing, double re);

}  // namespace mpsfem::fluid
