#include "mpsfem/fluid/free_surface.hpp"

#include "mpsfem/fluid/kernel.hpp"

namespace mpsfem::fluid {

void detect_free_surface(Particles& particles, const NeighbourList& neighbours, const FreeSurfaceModel& model) {
  const int n = static_cast<int>(particles.size());
  const FreeSurfaceThresholds& limits = model.thresholds;
  const double asymmetry_limit = limits.asymmetry * model.asymmetry0;
  const double void_limit = limits.void_asymmetry * model.asymmetry0_wide;
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    if (particles.kind[i] == Kind::Dummy) {
      particles.free_surface[i] = 0;
      continue;
    }
    const Vec2& ri = particles.position[i];
    auto asymmetry = [&](double re, double n0) {  // |F| of eq. 9 over re
      Vec2 f = Vec2::Zero();
      neighbours.for_each(i, re, [&](int j, double r) {
        if (r > 0.0) f += (ri - particles.position[j]) * (kernel_weight(r, re) / r);
      });
      return kDimensions / n0 * f.norm();
    };
    const double ratio = particles.number_density[i] / model.n0;
    const bool sparse = ratio < limits.density;
    // A wall particle has dummies behind it, so F says little; below beta n0 it lies at the waterline
    // (submerged ones have n = n0). Left as an unknown, its low n gives it a strong suction.
    bool surface = ratio < (particles.kind[i] == Kind::Wall ? limits.density : limits.density_alone);
    if (!surface && (limits.either || sparse)) {
      surface = asymmetry(model.re, model.n0) > asymmetry_limit;
      if (!surface && limits.either && sparse)  // only the number density marks it
        surface = limits.void_asymmetry <= 0.0 || asymmetry(model.re_wide, model.n0_wide) > void_limit;
    }
    particles.free_surface[i] = surface;
  }
}

void assign_surface_pressure(Particles& particles, const NeighbourList& neighbours, const SurfacePressureModel& model) {
  const int n = static_cast<int>(particles.size());
  const double reach = 1.5 * model.spacing, below = -0.5 * model.spacing;
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    if (particles.kind[i] == Kind::Wall) {
      bool touched = false, wet = false;
      neighbours.for_each(i, reach, [&](int j, double) {
        if (particles.kind[j] != Kind::Fluid) return;
        touched = true;
        wet = wet || (particles.position[j] - particles.position[i]).dot(model.up) >= below;
      });
      if (!touched) {
        particles.free_surface[i] = kDryWall;
        particles.pressure[i] = 0.0;
      } else if (particles.free_surface[i]) {
        particles.pressure[i] = wet ? model.pressure : 0.0;
      }
    } else if (particles.kind[i] == Kind::Fluid && particles.free_surface[i]) {
      particles.pressure[i] = model.pressure;
    }
  }
}

}  // namespace mpsfem::fluid
