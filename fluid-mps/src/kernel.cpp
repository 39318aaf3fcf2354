#include "mpsfem/fluid/kernel.hpp"

#include <algorithm>
#include <cmath>

namespace mpsfem::fluid {

double Radii::largest() const { return std::max(largest_short(), laplacian); }
double Radii::largest_short() const { return std::max({number_density, gradient, divergence}); }

namespace {

// Calls fn(dx, dy, r) for every lattice neighbour within re of the origin; with
// half_plane only those with dy <= 0 (the particle sits on a flat free surface).
template <class Fn>
void for_each_lattice_neighbour(double spacing, double re, bool half_plane, Fn&& fn) {
  const int reach = static_cast<int>(std::ceil(re / spacing));
  for (int ix = -reach; ix <= reach; ++ix)
    for (int iy = -reach; iy <= (half_plane ? 0 : reach); ++iy) {
      if (ix == 0 && iy == 0) continue;
      const double dx = ix * spacing, dy = iy * spacing;
      const double r = std::hypot(dx, dy);
      if (r < re) fn(dx, dy, r);
    }
}

// |F| of eq. 9 over radius re (scaled by d / n0) for a particle on a flat surface of the half lattice: with the
// neighbours below, F points up.
double flat_surface_asymmetry(double spacing, double re, double n0) {
  double fx = 0.0, fy = 0.0;
  for_each_lattice_neighbour(spacing, re, true, [&](double dx, double dy, double r) {
    const double w = kernel_weight(r, re);
    fx -= dx / r * w;
    fy -= dy / r * w;
  });
  return kDimensions / n0 * std::hypot(fx, fy);
}

}  // namespace

double lattice_number_density(double spacing, double re) {
  double n = 0.0;
  for_each_lattice_neighbour(spacing, re, false, [&](double, double, double r) { n += kernel_weight(r, re); });
  return n;
}

LatticeConstants lattice_constants(double spacing, const Radii& radii) {
  LatticeConstants c{};
  c.n0_number_density = lattice_number_density(spacing, radii.number_density);
  c.n0_gradient = lattice_number_density(spacing, radii.gradient);
  c.n0_divergence = lattice_number_density(spacing, radii.divergence);
  c.n0_laplacian = lattice_number_density(spacing, radii.laplacian);

  double weighted_r2 = 0.0;
  for_each_lattice_neighbour(spacing, radii.laplacian, false,
                             [&](double, double, double r) { weighted_r2 += r * r * kernel_weight(r, radii.laplacian); });
  c.lambda = weighted_r2 / c.n0_laplacian;

  c.surface_asymmetry = flat_surface_asymmetry(spacing, radii.number_density, c.n0_number_density);
  c.surface_asymmetry_laplacian = flat_surface_asymmetry(spacing, radii.laplacian, c.n0_laplacian);
  return c;
}

}  // namespace mpsfem::fluid
