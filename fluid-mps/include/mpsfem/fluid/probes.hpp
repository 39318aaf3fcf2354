// Measurements at fixed places: pressure at a point and water level at a vertical line.
#pragma once

#include "mpsfem/fluid/particles.hpp"

#include <string>

namespace mpsfem::fluid {

struct Probe {
  enum class Type { Pressure, Level };
  std::string name;
  Type type = Type::Pressure;
  Vec2 at = Vec2::Zero();  // a level gauge uses at.x() only
};

// Pressure: kernel-weighted (radius re) average over the fluid and wall particles near the
// point, 0 where there are none (dry). Level: top edge (centre + l0/2) of the highest fluid
// particle within one spacing of the gauge line, 0 where there is none.
double measure(const Probe& probe, const Particles& particles, double spacing, double re);

// Front of the water: right edge of the rightmost fluid particle (centre + l0/2).
double water_front(const Particles& particles, double spacing);

}  // namespace mpsfem::fluid
