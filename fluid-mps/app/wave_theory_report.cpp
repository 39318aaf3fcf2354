#include "wave_theory_report.hpp"

#include "mpsfem/fluid/wave_theory.hpp"

#include <fmt/format.h>

#include <numbers>

namespace mpsfem::fluid {

std::string wave_theory_json(const WavemakerSettings& wave, double gravity) {
  const double k = wavenumber(wave.period, wave.depth, gravity), kd = k * wave.depth;
  const double height_per_stroke = biesel_height_per_stroke(kd);
  const double omega = 2.0 * std::numbers::pi / wave.period;
  // 17 significant digits: the double read back on the Python side is the one computed here.
  return fmt::format(
      "{{\"height\": {:.17g}, \"period\": {:.17g}, \"depth\": {:.17g}, \"ramp_periods\": {:.17g}, \"gravity\": {:.17g}, "
      "\"wavenumber\": {:.17g}, \"wavelength\": {:.17g}, \"phase_speed\": {:.17g}, \"group_speed\": {:.17g}, "
      "\"height_per_stroke\": {:.17g}, \"stroke\": {:.17g}, \"stokes_second_harmonic\": {:.17g}}}",
      wave.height, wave.period, wave.depth, wave.ramp_periods, gravity, k, 2.0 * std::numbers::pi / k, omega / k,
      group_speed(wave.period, wave.depth, gravity), height_per_stroke, wave.height / height_per_stroke,
      stokes_second_harmonic(wave.height, kd, k));
}

}  // namespace mpsfem::fluid
