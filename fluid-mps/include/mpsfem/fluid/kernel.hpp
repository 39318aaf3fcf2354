// The MPS weight function (paper eq. 2) and the constants of the particle interaction
// models (n0 of eq. 7 and lambda of eq. 6), taken on the ideal square lattice.
#pragma once

namespace mpsfem::fluid {

inline constexpr int kDimensions = 2;

// W(r) = re / (0.85 r + 0.15 re) - 1 for r < re, else 0. Finite at r = 0.
inline double kernel_weight(double r, double re) {
  return r < re ? re / (0.85 * r + 0.15 * re) - 1.0 : 0.0;
}

// Influence radii in metres, one per model.
struct Radii {
  double number_density;
  double gradient;
  double divergence;
  double laplacian;

  static Radii in_spacings(double spacing, double number_density = 2.1, double gradient = 2.1,
                           double divergence = 2.1, double laplacian = 4.0) {
    return {number_density * spacing, gradient * spacing, divergence * spacing, laplacian * spacing};
  }
  double largest() const;
  double largest_short() const;  // of the models other than the Laplacian
};

// Sums over the neighbours of one particle of the ideal square lattice of spacing l0.
struct LatticeConstants {
  double n0_number_density;  // eq. 7 with the number-density radius: the reference density
  double n0_gradient;
  double n0_divergence;
  double n0_laplacian;
  double lambda;             // eq. 6 with the Laplacian radius
  double surface_asymmetry;  // |F|0 of eq. 9: a particle on a flat surface of the half lattice
  double surface_asymmetry_laplacian;  // the same over the Laplacian radius (its n0)
};

// n0 of eq. 7 on the full lattice for radius re.
double lattice_number_density(double spacing, double re);
LatticeConstants lattice_constants(double spacing, const Radii& radii);

}  // namespace mpsfem::fluid
