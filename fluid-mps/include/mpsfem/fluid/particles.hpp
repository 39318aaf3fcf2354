// The particle set: structure of arrays, one entry per particle.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace mpsfem::fluid {

using Vec2 = Eigen::Vector2d;

// Fluid particles move with the flow. Wall particles (one layer on every solid surface) and dummy particles (two
// layers behind it) are the solid: both are ghosts of the fluid with a pressure from the wall condition
// (wall_condition.hpp); the wall layer is the one whose pressure loads a body. Wall and dummy particles of a body
// carry its index in `body`.
enum class Kind : std::int8_t { Fluid = 0, Wall = 1, Dummy = 2 };

const char* kind_name(Kind kind);

// Values of Particles::free_surface. A dry solid particle (no fluid in front of it within the Laplacian radius,
// wall_condition.hpp) has p = 0 and takes no part in the pressure Poisson stencil or the pressure gradient: the dry
// side of a thin plate is not a free surface, and seen as one (p = 0 a spacing behind the wet face) it pulled the
// wet face's pressure down or, left an unknown, took the wet face's pressure and cancelled the load.
inline constexpr std::uint8_t kOnSurface = 1;
inline constexpr std::uint8_t kDryWall = 2;
inline bool is_dry_wall(const std::vector<std::uint8_t>& free_surface, int i) { return free_surface[i] == kDryWall; }

inline constexpr int kNoBody = -1;
inline constexpr int kPaddleBody = -2;  // the tank's left wall when it is a piston paddle

struct Particles {
  std::vector<Vec2> position;
  std::vector<Vec2> velocity;
  std::vector<double> pressure;
  std::vector<double> number_density;
  std::vector<Kind> kind;
  std::vector<int> body;                    // index of the body; kNoBody for fluid and tank, kPaddleBody for the paddle
  std::vector<std::uint8_t> free_surface;   // this step: 0 unknown, kOnSurface or kDryWall (both Dirichlet)
  std::vector<std::int64_t> id;             // stable across reordering and removal

  std::size_t size() const { return position.size(); }
  void add(const Vec2& at, Kind kind, int body = kNoBody);
  // Rearranges every array so that new slot k holds old particle order[k].
  void permute(const std::vector<int>& order);
  // Drops the particles whose flag is 0, keeping the order of the rest.
  void keep(const std::vector<std::uint8_t>& keep_flags);
  std::size_t count(Kind which) const;
  // Gives the particles the ids they had (a run read back from a restart file); new ones continue after the largest.
  void restore_ids(const std::vector<std::int64_t>& ids);

 private:
  std::int64_t next_id_ = 0;
};

}  // namespace mpsfem::fluid
