#include "mpsfem/fluid/wave_theory.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace mpsfem::fluid {

double wavenumber(double period, double depth, double gravity) {
  if (!(period > 0.0) || !(depth > 0.0)) throw std::invalid_argument("wavenumber: period and depth must be positive");
  const double omega = 2.0 * std::numbers::pi / period;
  // Newton on f(k) = g k tanh(kd) - w^2, from the deep-water guess (f is increasing and convex
  // enough that this converges in a few steps for every depth).
  double k = std::max(omega * omega / gravity, omega / std::sqrt(gravity * depth));
  for (int i = 0; i < 50; ++i) {
    const double t = std::tanh(k * depth);
    const double f = gravity * k * t - omega * omega;
    const double df = gravity * (t + k * depth * (1.0 - t * t));
    const double step = f / df;
    k -= step;
    if (std::abs(step) < 1e-14 * k) return k;
  }
  throw std::runtime_error("wavenumber: the dispersion relation did not converge");
}

double biesel_height_per_stroke(double kd) {
  const double s = std::sinh(kd);
  return 4.0 * s * s / (std::sinh(2.0 * kd) + 2.0 * kd);
}

PistonMotion piston_motion(const WaveParameters& wave) {
  const double k = wavenumber(wave.period, wave.depth, wave.gravity), kd = k * wave.depth;
  const double m1 = biesel_height_per_stroke(kd);
  const double s = std::sinh(kd);
  const double a2 = wave.height * wave.height / (32.0 * wave.depth) * (3.0 * std::cosh(kd) / (s * s * s) - 2.0 / m1);
  return {k, wave.height / m1, a2, 2.0 * std::numbers::pi / wave.period};
}

namespace {

// (1 - cos(pi t / ramp)) / 2 and its time derivative; 1 and 0 once the ramp is over.
std::pair<double, double> fade_in(double t, double ramp) {
  if (t >= ramp) return {1.0, 0.0};
  if (t <= 0.0) return {0.0, 0.0};
  const double a = std::numbers::pi / ramp;
  return {0.5 * (1.0 - std::cos(a * t)), 0.5 * a * std::sin(a * t)};
}

}  // namespace

double PistonMotion::position(double t, double ramp, bool second_order) const {
  const double x = 0.5 * stroke * std::sin(omega * t) + (second_order ? second_harmonic * std::sin(2.0 * omega * t) : 0.0);
  return fade_in(t, ramp).first * x;
}

double PistonMotion::velocity(double t, double ramp, bool second_order) const {
  const double x = 0.5 * stroke * std::sin(omega * t) + (second_order ? second_harmonic * std::sin(2.0 * omega * t) : 0.0);
  const double dx = 0.5 * stroke * omega * std::cos(omega * t) +
                    (second_order ? 2.0 * omega * second_harmonic * std::cos(2.0 * omega * t) : 0.0);
  const auto [f, df] = fade_in(t, ramp);
  return f * dx + df * x;
}

double group_speed(double period, double depth, double gravity) {
  const double k = wavenumber(period, depth, gravity), kd = k * depth;
  return 2.0 * std::numbers::pi / period / k * 0.5 * (1.0 + 2.0 * kd / std::sinh(2.0 * kd));
}

double stokes_second_harmonic(double height, double kd, double wavenumber) {
  const double c = 1.0 / std::tanh(kd);
  return wavenumber * height * height / 16.0 * (3.0 * c * c * c - c);
}

}  // namespace mpsfem::fluid
