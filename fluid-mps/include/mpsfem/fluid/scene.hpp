// A fluid scene read from a case file ([fluid], [tank], [water], [wavemaker], [sponge], [[probes]],
// [[bodies]], [time]; see fluid-mps/CASE.md) and the particles it starts from. The wavemaker and
// the sponge are kept in FluidSettings, so the Simulation built from the scene runs them.
#pragma once

#include "mpsfem/case_file.hpp"
#include "mpsfem/fluid/particle_generation.hpp"
#include "mpsfem/fluid/probes.hpp"
#include "mpsfem/fluid/simulation.hpp"

#include <string>
#include <vector>

namespace mpsfem::fluid {

struct Body {
  std::string name;
  bool flexible = false;
  Plate plate;
};

struct Scene {
  FluidSettings fluid;
  double tank_width = 0.0, tank_height = 0.0;
  std::vector<Rectangle> water;
  std::vector<Body> bodies;
  std::vector<Probe> probes;
  double end_time = 0.0;
};

// Reads and checks every key this solver owns; errors name the file and the key. With
// read_time = false, [time] is left to the coupler (coupled runs get dt from CONFIG).
Scene read_scene(cases::CaseFile& file, bool read_time = true);

// Only what the wavemaker's theory needs: [tank], [water], [wavemaker] and [fluid] spacing and gravity (the other keys
// of [fluid] are not checked), so that a case whose fluid is another program (solver = "external") is read too.
Scene read_wavemaker_scene(cases::CaseFile& file);

// Tank walls (with the bottom extended under a piston paddle), water blocks and bodies (water
// inside a body is removed).
Particles build_particles(const Scene& scene);

}  // namespace mpsfem::fluid
