#include "mpsfem/structure/damping.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace mpsfem::structure {

RayleighCoefficients rayleigh_from_ratios(double z1, double z2, double f1, double f2) {
  if (!(f1 > 0.0) || !(f2 > 0.0) || f1 == f2)
    throw std::invalid_argument("Rayleigh damping needs two different positive frequencies");
  const double w1 = 2.0 * std::numbers::pi * f1, w2 = 2.0 * std::numbers::pi * f2;
  // Solve [1/(2 w1), w1/2; 1/(2 w2), w2/2] [a1; a2] = [z1; z2].
  const double det = (w2 / w1 - w1 / w2) / 4.0;
  RayleighCoefficients c;
  c.mass = (z1 * w2 / 2.0 - z2 * w1 / 2.0) / det;
  c.stiffness = (z2 / (2.0 * w1) - z1 / (2.0 * w2)) / det;
  return c;
}

}  // namespace mpsfem::structure
