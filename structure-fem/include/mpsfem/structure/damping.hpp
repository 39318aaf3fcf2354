// Rayleigh damping C = mass * M + stiffness * K.
#pragma once

namespace mpsfem::structure {

struct RayleighCoefficients {
  double mass = 0.0;       // alpha1 [1/s]
  double stiffness = 0.0;  // alpha2 [s]
};

// The coefficients giving damping ratio z1 at frequency f1 [Hz] and z2 at f2 [Hz],
// from zeta(omega) = alpha1 / (2 omega) + alpha2 omega / 2.
RayleighCoefficients rayleigh_from_ratios(double z1, double z2, double f1, double f2);

}  // namespace mpsfem::structure
