// Reads the structure's part of a case file (keys documented in structure-fem/CASE.md)
// through the strict case reader: unknown keys and bad values name the file and key.
#pragma once

#include <optional>
#include <vector>

#include "mpsfem/case_file.hpp"
#include "mpsfem/structure/beam_model.hpp"
#include "mpsfem/structure/load.hpp"
#include "mpsfem/structure/newmark.hpp"

namespace mpsfem::structure {

struct TimeSpan {
  double end = 0.0;
  double dt = 0.0;
};

struct StructureCase {
  std::vector<BodySpec> bodies;  // flexible bodies, in case-file order
  NewmarkParameters newmark;
  NewtonSettings newton;
  Eigen::Vector2d gravity = Eigen::Vector2d::Zero();
  double energy_growth_limit = 0.01;  // check_energy_growth() (energy.hpp)
  std::optional<AnalyticLoad> load;  // [structure.load]
  std::optional<TimeSpan> time;      // [time], read for standalone runs
};

// `standalone`: also read [time] end, dt (a coupled run gets dt from the coupler).
StructureCase read_structure_case(cases::CaseFile& file, bool standalone);

}  // namespace mpsfem::structure
