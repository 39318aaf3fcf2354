#include "mpsfem/fluid/wall_condition.hpp"

#include "mpsfem/fluid/kernel.hpp"

namespace mpsfem::fluid {

void mark_wall_condition(Particles& particles, const NeighbourList& neighbours, const WallConditionModel& model,
                         std::vector<Vec2>& facing) {
  const int n = static_cast<int>(particles.size());
  facing.assign(particles.size(), Vec2::Zero());
#pragma omp parallel for schedule(static)
  for (int s = 0; s < n; ++s) {
    if (particles.kind[s] == Kind::Fluid) continue;
    const Vec2& rs = particles.position[s];
    Vec2 away = Vec2::Zero();
    neighbours.for_each(s, model.re_facing, [&](int k, double r) {
      if (r > 0.0 && particles.kind[k] != Kind::Fluid && particles.body[k] == particles.body[s]) away += (rs - particles.position[k]) * (kernel_weight(r, model.re_facing) / r);
    });
    const double size = away.norm();
    if (size >= model.facing_floor) facing[s] = away / size;
  }
  // Touched: a fluid particle it sees is within the contact distance of it (the face is in the water).
  std::vector<char> touched(particles.size(), 0), sees_fluid(particles.size(), 0);
#pragma omp parallel for schedule(static)
  for (int s = 0; s < n; ++s) {
    if (particles.kind[s] == Kind::Fluid) continue;
    neighbours.for_each(s, model.re_wet, [&](int f, double r) {
      if (particles.kind[f] != Kind::Fluid || !sees(facing, particles, f, s)) return;
      sees_fluid[s] = 1;
      if (r < model.contact) touched[s] = 1;
    });
  }
#pragma omp parallel for schedule(static)
  for (int s = 0; s < n; ++s) {
    if (particles.kind[s] == Kind::Fluid) continue;
    bool wet = touched[s] != 0;
    if (!wet && sees_fluid[s]) {
      neighbours.for_each(s, model.re_facing, [&](int c, double) {
        wet = wet || (touched[c] && particles.body[c] == particles.body[s] &&
                      facing[c].dot(particles.position[s] - particles.position[c]) < -model.behind);
      });
    }
    wet = wet && sees_fluid[s];
    particles.free_surface[s] = wet ? 0 : kDryWall;
    if (!wet) particles.pressure[s] = 0.0;
  }
}

}  // namespace mpsfem::fluid
