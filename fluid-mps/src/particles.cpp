#include "mpsfem/fluid/particles.hpp"

#include <algorithm>

namespace mpsfem::fluid {

const char* kind_name(Kind kind) {
  switch (kind) {
    case Kind::Fluid: return "fluid";
    case Kind::Wall: return "wall";
    case Kind::Dummy: return "dummy";
  }
  return "?";
}

void Particles::add(const Vec2& at, Kind which, int body_index) {
  position.push_back(at);
  velocity.push_back(Vec2::Zero());
  pressure.push_back(0.0);
  number_density.push_back(0.0);
  kind.push_back(which);
  body.push_back(body_index);
  free_surface.push_back(0);
  id.push_back(next_id_++);
}

namespace {

template <class T>
void gather(std::vector<T>& values, const std::vector<int>& order) {
  std::vector<T> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = values[static_cast<std::size_t>(order[k])];
  values.swap(out);
}

template <class Fn>
void for_each_array(Particles& p, Fn&& fn) {
  fn(p.position);
  fn(p.velocity);
  fn(p.pressure);
  fn(p.number_density);
  fn(p.kind);
  fn(p.body);
  fn(p.free_surface);
  fn(p.id);
}

}  // namespace

void Particles::permute(const std::vector<int>& order) {
  for_each_array(*this, [&](auto& values) { gather(values, order); });
}

void Particles::keep(const std::vector<std::uint8_t>& keep_flags) {
  std::vector<int> order;
  order.reserve(size());
  for (std::size_t i = 0; i < size(); ++i)
    if (keep_flags[i]) order.push_back(static_cast<int>(i));
  permute(order);
}

std::size_t Particles::count(Kind which) const {
  return static_cast<std::size_t>(std::count(kind.begin(), kind.end(), which));
}

void Particles::restore_ids(const std::vector<std::int64_t>& ids) {
  id = ids;
  next_id_ = ids.empty() ? 0 : *std::max_element(ids.begin(), ids.end()) + 1;
}

}  // namespace mpsfem::fluid
