// `mpsfem-fluid wave-theory`: the piston wavemaker's theory as JSON, so that the Python analyses take the wave the
// solver makes (its depth rule, its dispersion relation, Biesel's stroke) from here and define none of it again.
#pragma once

#include "mpsfem/fluid/wavemaker.hpp"

#include <string>

namespace mpsfem::fluid {

// One JSON object: the wavemaker's height, period, depth, ramp_periods and the gravity given, and from them
// wavenumber, wavelength, phase_speed, group_speed, height_per_stroke, stroke, and stokes_second_harmonic (the bound
// second harmonic of the elevation).
std::string wave_theory_json(const WavemakerSettings& wave, double gravity);

}  // namespace mpsfem::fluid
