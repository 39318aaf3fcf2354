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
    if (particles.kind[i] != Kind::Fluid) continue;
    const Vec2& ri = particles.position[i];
    auto asymmetry = [&](double re, double n0) {  // |F| of eq. 9 over re
      Vec2 f = Vec2::Zero();
      neighbours.for_each(i, re, [&](int j, double r) {
        if (r > 0.0) f += (ri - particles.position[j]) * (kernel_weight(r, re) / r);
      });
      return kDimensions / n0 * f.norm();
    };
    const double ratio = particles.number_density[i] / model.n0;
    bool surface = ratio < limits.density_alone || asymmetry(model.re, model.n0) > asymmetry_limit;
    if (!surface && ratio < limits.density)  // only the number density marks it
      surface = limits.void_asymmetry <= 0.0 || asymmetry(model.re_wide, model.n0_wide) > void_limit;
    particles.free_surface[i] = surface ? kOnSurface : 0;
  }
}

void assign_surface_pressure(Particles& particles, double pressure) {
  const int n = static_cast<int>(particles.size());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i)
    if (particles.kind[i] == Kind::Fluid && particles.free_surface[i]) particles.pressure[i] = pressure;
}

}  // namespace mpsfem::fluid
