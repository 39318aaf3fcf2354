#include "mpsfem/fluid/particle_generation.hpp"

#include <algorithm>
#include <cmath>

namespace mpsfem::fluid {

namespace {

constexpr int kSolidLayers = 3;  // one wall layer and two dummy layers

int lattice_count(double length, double spacing) {
  return std::max(1, static_cast<int>(std::lround(length / spacing)));
}

Kind solid_kind(int depth) { return depth == 0 ? Kind::Wall : Kind::Dummy; }

// Plate-local frame: s along the centre line from start, t across it (positive on the left).
struct PlateFrame {
  Vec2 origin, along, across;
  double length, half_thickness;
  explicit PlateFrame(const Plate& plate)
      : origin(plate.start), along((plate.end - plate.start).normalized()), across(-along.y(), along.x()),
        length((plate.end - plate.start).norm()), half_thickness(0.5 * plate.thickness) {}
  Vec2 local(const Vec2& at) const {
    const Vec2 d = at - origin;
    return {d.dot(along), d.dot(across)};
  }
};

}  // namespace

void add_water_block(Particles& particles, const Rectangle& block, double spacing) {
  const int i0 = static_cast<int>(std::ceil(block.lower.x() / spacing - 0.5));
  const int j0 = static_cast<int>(std::ceil(block.lower.y() / spacing - 0.5));
  const double eps = 1e-9 * spacing;
  for (int j = j0; (j + 0.5) * spacing < block.upper.y() - eps; ++j)
    for (int i = i0; (i + 0.5) * spacing < block.upper.x() - eps; ++i)
      particles.add({(i + 0.5) * spacing, (j + 0.5) * spacing}, Kind::Fluid);
}

void add_tank_walls(Particles& particles, double width, double height, double spacing, double bottom_extension_left) {
  const int nx = lattice_count(width, spacing), ny = lattice_count(height, spacing);
  const int extra = bottom_extension_left > 0.0 ? static_cast<int>(std::ceil(bottom_extension_left / spacing - 1e-9)) : 0;
  for (int j = -kSolidLayers; j < ny; ++j)
    for (int i = -kSolidLayers - extra; i < nx + kSolidLayers; ++i) {
      if (i < -kSolidLayers && j >= 0) continue;  // the extension is bottom only
      const int out_x = i < 0 ? -i : std::max(i - (nx - 1), 0);
      const int out_y = j < 0 ? -j : 0;
      // Under a sliding paddle the bottom keeps its own layering (its top row is wall all along),
      // since any of those particles may end up below the paddle's wall column or in the water.
      const bool under_paddle = extra > 0 && i < 0 && j < 0;
      const int layer = under_paddle ? out_y : std::max(out_x, out_y);  // 1: wall, 2 and 3: dummy
      if (layer == 0) continue;
      particles.add({(i + 0.5) * spacing, (j + 0.5) * spacing}, solid_kind(layer - 1));
    }
}

void add_plate(Particles& particles, const Plate& plate, double spacing, int body) {
  const PlateFrame frame(plate);
  const int ns = lattice_count(frame.length, spacing), nt = lattice_count(plate.thickness, spacing);
  const double ds = frame.length / ns, dt = plate.thickness / nt;
  for (int k = 0; k < nt; ++k)
    for (int i = 0; i < ns; ++i) {
      const int depth = std::min({i, ns - 1 - i, k, nt - 1 - k});
      if (depth >= kSolidLayers) continue;
      const Vec2 at = frame.origin + ((i + 0.5) * ds) * frame.along + ((k + 0.5) * dt - frame.half_thickness) * frame.across;
      particles.add(at, solid_kind(depth), body);
    }
}

Vec2 plate_surface_normal(const Plate& plate, const Vec2& at) {
  const PlateFrame frame(plate);
  const Vec2 local = frame.local(at);
  // Distance to each face; the nearest one is the surface the particle lies on.
  const double to_side = frame.half_thickness - std::abs(local.y());
  const double to_end = std::min(local.x(), frame.length - local.x());
  if (to_side <= to_end) return local.y() >= 0.0 ? frame.across : Vec2(-frame.across);
  return local.x() < 0.5 * frame.length ? Vec2(-frame.along) : frame.along;
}

void clear_plate_region(Particles& particles, const Plate& plate, double spacing) {
  const PlateFrame frame(plate);
  // A particle whose centre lies half a spacing from the plate's face is the first row of water against it (as
  // against the tank walls): keep it. Measuring exactly l0/2 made the outcome a matter of rounding, and a lost row
  // left the face two spacings from the water, flagged as free surface, carrying no pressure (measured: the
  // elastic gate's wet face read 0 Pa under 0.6-1.3 kPa of water).
  const double margin = 0.45 * spacing;
  std::vector<std::uint8_t> keep(particles.size(), 1);
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (particles.body[i] >= 0) continue;  // another body's particle
    const Vec2 local = frame.local(particles.position[i]);
    const bool inside = local.x() > -margin && local.x() < frame.length + margin &&
                        std::abs(local.y()) < frame.half_thickness + margin;
    keep[i] = !inside;
  }
  particles.keep(keep);
}

}  // namespace mpsfem::fluid
