// Dam break of Martin & Moyce (1952): column a = 2.25 in = 0.05715 m wide, 2a high (n^2 = 2), in a
// tank 8a long. Reference data (experiment, Table 2 and Table 6 as transcribed in TormodLandet/Ocellaris
// scripts/plot_dam_break.py @44fd559f):
//   cases/reference/dambreak/ocellaris_mm_table2_surge_front.txt   T = t sqrt(2g/a)  vs Z = x_front / a
//   cases/reference/dambreak/ocellaris_mm_table6_column_height.txt tau = t sqrt(g/a) vs H = h / (2a)
// The simulation is interpolated linearly in time at the data's T and tau.
// Surge front: right edge (centre + l0/2) of the rightmost fluid particle whose centre lies within
// one spacing of the floor (y < l0), as the front probe measures it. Column height: top edge of the
// highest fluid particle in the first column of the lattice (centre within l0 of the left wall), as the
// level probe measures it.
// Also volume conservation: fluid particle count and mean number density of interior particles.
#include "mpsfem/fluid/probes.hpp"
#include "mpsfem/fluid/scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>
#include <sstream>
#include <string>
#include <vector>

#ifndef MPSFEM_DAMBREAK_DATA
#define MPSFEM_DAMBREAK_DATA "cases/reference/dambreak"
#endif

namespace mpsfem::fluid {
namespace {

constexpr double kA = 0.05715, kG = 9.81, kEnd = 0.24;

std::vector<std::pair<double, double>> read_table(const std::string& name) {
  const std::string path = std::string(MPSFEM_DAMBREAK_DATA) + "/" + name;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read the reference table " + path);
  std::vector<std::pair<double, double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    double x, y;
    if (s >> x >> y) rows.emplace_back(x, y);
  }
  if (rows.empty()) throw std::runtime_error("the reference table " + path + " has no rows");
  return rows;
}

struct DamBreakRun {
  std::vector<double> time, front, height;
  std::size_t fluid_start = 0, fluid_end = 0;
  double density_drift = 0.0;
};

// One run per resolution (a / spacing), shared by the checks.
const DamBreakRun& run(int per_a) {
  static std::map<int, DamBreakRun> runs;
  if (auto found = runs.find(per_a); found != runs.end()) return found->second;
  const double kSpacing = kA / per_a;
  DamBreakRun& r = runs[per_a];
  {
    const std::string text = "[fluid]\nsolver = \"mps\"\nspacing = " + std::to_string(kSpacing) +
                             "\nadaptive_time_step = true\n[tank]\nwidth = " + std::to_string(8 * kA) +
                             "\nheight = " + std::to_string(3 * kA) + "\n[[water.blocks]]\nx = [0.0, " +
                             std::to_string(kA) + "]\ny = [0.0, " + std::to_string(2 * kA) +
                             "]\n[time]\nend = " + std::to_string(kEnd) + "\ndt = 2e-4\n";
    auto file = cases::CaseFile::parse(text, "dambreak.toml");
    const Scene scene = read_scene(file);
    Simulation sim(scene.fluid, build_particles(scene));
    r.fluid_start = sim.particles().count(Kind::Fluid);
    const Probe column{"column", Probe::Type::Level, {0.0, 0.0}}, front{"front", Probe::Type::Front, {0.0, 0.0}};
    while (sim.time() < kEnd - 1e-12) {
      sim.step(sim.next_time_step());
      const Particles& p = sim.particles();
      double n_sum = 0.0;
      int n_count = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.kind[i] != Kind::Fluid) continue;
        if (!p.free_surface[i] && p.number_density[i] > 0.97 * sim.lattice().n0_number_density) {
          n_sum += p.number_density[i];
          ++n_count;
        }
      }
      r.time.push_back(sim.time());
      r.front.push_back(measure(front, p, kSpacing, sim.radii().number_density));
      r.height.push_back(measure(column, p, kSpacing, sim.radii().number_density));
      if (n_count > 0)
        r.density_drift = std::max(r.density_drift, std::abs(n_sum / n_count / sim.lattice().n0_number_density - 1.0));
    }
    r.fluid_end = sim.particles().count(Kind::Fluid);
  }
  return r;
}

double at(const std::vector<double>& t, const std::vector<double>& v, double when) {
  for (std::size_t k = 1; k < t.size(); ++k)
    if (t[k] >= when) return v[k - 1] + (v[k] - v[k - 1]) * (when - t[k - 1]) / (t[k] - t[k - 1]);
  return v.back();
}

class DamBreak : public ::testing::TestWithParam<int> {};

// Issue 29, criterion 4: the front within 10% of Table 2 up to T = 2.5, the residual column within 5% of Table 6 up
// to tau = 2.5, at a/20 and a/40.
TEST_P(DamBreak, Issue29SurgeFrontWithin10PercentUpToT2_5) {
  const DamBreakRun& r = run(GetParam());
  double worst = 0.0;
  int compared = 0;
  for (const auto& [big_t, z] : read_table("ocellaris_mm_table2_surge_front.txt")) {
    if (big_t > 2.5) continue;
    const double t = big_t / std::sqrt(2.0 * kG / kA);
    const double simulated = at(r.time, r.front, t) / kA;
    const double error = std::abs(simulated / z - 1.0);
    worst = std::max(worst, error);
    std::printf("dambreak a/%d front: T = %.2f  Z = %.3f (experiment %.2f)  error %.3f\n", GetParam(), big_t, simulated,
                z, error);
    EXPECT_LT(error, 0.10) << "T = " << big_t;
    ++compared;
  }
  EXPECT_GE(compared, 5);
  RecordProperty("worst_front_error", std::to_string(worst));
}

TEST_P(DamBreak, Issue29ColumnHeightWithin5PercentUpToTau2_5) {
  const DamBreakRun& r = run(GetParam());
  double worst = 0.0;
  int compared = 0;
  for (const auto& [tau, h] : read_table("ocellaris_mm_table6_column_height.txt")) {
    if (tau > 2.5) continue;
    const double simulated = at(r.time, r.height, tau / std::sqrt(kG / kA)) / (2.0 * kA);
    const double error = std::abs(simulated / h - 1.0);
    worst = std::max(worst, error);
    std::printf("dambreak a/%d column: tau = %.2f  H = %.3f (experiment %.2f)  error %.3f\n", GetParam(), tau,
                simulated, h, error);
    EXPECT_LT(error, 0.05) << "tau = " << tau;
    ++compared;
  }
  EXPECT_GE(compared, 5);
  RecordProperty("worst_height_error", std::to_string(worst));
}

TEST_P(DamBreak, VolumeConserved) {
  const DamBreakRun& r = run(GetParam());
  std::printf("dambreak a/%d: fluid particles %zu -> %zu, largest drift of mean interior n/n0 %.4f (tolerance 0.01)\n",
              GetParam(), r.fluid_start, r.fluid_end, r.density_drift);
  EXPECT_EQ(r.fluid_end, r.fluid_start);
  EXPECT_LT(r.density_drift, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Resolutions, DamBreak, ::testing::Values(20, 40),
                         [](const ::testing::TestParamInfo<int>& info) { return "a_over_" + std::to_string(info.param); });

}  // namespace
}  // namespace mpsfem::fluid
