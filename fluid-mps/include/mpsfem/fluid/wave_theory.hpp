// Linear and second-order theory of a piston wavemaker in water of constant depth:
// the dispersion relation, Biesel's transfer function (wave height per stroke), Madsen's
// (1971) second-order correction of the piston motion, and the second harmonic of a
// Stokes second-order wave. These set the paddle's stroke and give the waves a numerical
// tank is checked against.
#pragma once

namespace mpsfem::fluid {

struct WaveParameters {
  double period;  // T [s]
  double depth;   // d [m]
  double height;  // H [m], crest to trough
  double gravity = 9.81;
};

// k [1/m] with (2 pi / T)^2 = g k tanh(k d).
double wavenumber(double period, double depth, double gravity = 9.81);

// H / S for a piston of full stroke S (peak to peak): 4 sinh^2(kd) / (sinh 2kd + 2kd).
double biesel_height_per_stroke(double kd);

struct PistonMotion {
  double wavenumber;       // k [1/m]
  double stroke;           // S [m], full first-order stroke
  double second_harmonic;  // A2 [m]: amplitude of the sin(2 w t) term (Madsen 1971)
  double omega;            // 2 pi / T

  // Paddle displacement from its mean position [m] and its velocity [m/s]: the first-order
  // sine, optionally with Madsen's second harmonic, faded in over `ramp` seconds with
  // (1 - cos) / 2 so the paddle starts at rest.
  double position(double t, double ramp, bool second_order) const;
  double velocity(double t, double ramp, bool second_order) const;
};

PistonMotion piston_motion(const WaveParameters& wave);

// Group speed c_g = c/2 (1 + 2kd / sinh 2kd), c = w / k: the speed of the fade-in's front.
double group_speed(double period, double depth, double gravity = 9.81);

// Amplitude of the second harmonic of the surface elevation, (k H^2 / 16)(3 coth^3 kd - coth kd).
double stokes_second_harmonic(double height, double kd, double wavenumber);

}  // namespace mpsfem::fluid
