#include "mpsfem/fluid/probes.hpp"

#include "mpsfem/fluid/kernel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mpsfem::fluid {

namespace {

double pressure_at(const Vec2& at, const Particles& particles, double re) {
  double weighted = 0.0, weights = 0.0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (particles.kind[i] == Kind::Dummy) continue;
    const double w = kernel_weight((particles.position[i] - at).norm(), re);
    weighted += w * particles.pressure[i];
    weights += w;
  }
  return weights > 0.0 ? weighted / weights : 0.0;
}

double level_at(double x, const Particles& particles, double spacing) {
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < particles.size(); ++i)
    if (particles.kind[i] == Kind::Fluid && std::abs(particles.position[i].x() - x) < spacing)
      top = std::max(top, particles.position[i].y());
  return std::isfinite(top) ? top + 0.5 * spacing : 0.0;
}

double front_along(double floor, const Particles& particles, double spacing) {
  double front = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const double height = particles.position[i].y() - floor;
    if (particles.kind[i] == Kind::Fluid && height >= 0.0 && height < spacing)
      front = std::max(front, particles.position[i].x());
  }
  return std::isfinite(front) ? front + 0.5 * spacing : 0.0;
}

}  // namespace

double measure(const Probe& probe, const Particles& particles, double spacing, double re) {
  switch (probe.type) {
    case Probe::Type::Pressure: return pressure_at(probe.at, particles, re);
    case Probe::Type::Level: return level_at(probe.at.x(), particles, spacing);
    case Probe::Type::Front: return front_along(probe.at.y(), particles, spacing);
  }
  return 0.0;
}

}  // namespace mpsfem::fluid
