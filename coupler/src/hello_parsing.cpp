#include "hello_parsing.hpp"

#include <algorithm>
#include <cmath>

#include "mpsfem/protocol/hub.hpp"

namespace mpsfem::coupler {

using protocol::FloatArray;
using protocol::ProtocolError;
using protocol::Reader;

namespace {

std::vector<Vec2> vectors(const FloatArray& a) {
  std::vector<Vec2> out(a.rows());
  for (std::size_t i = 0; i < a.rows(); ++i) out[i] = Vec2(a.at(i, 0), a.at(i, 1));
  return out;
}

// Body indices of `count` items, each mapped through `to_structure` (the role's own body list
// to the structure's).
std::vector<int> body_indices(const Reader& reader, std::size_t count, const std::vector<int>& to_structure) {
  const std::vector<std::int64_t> raw = reader.integers("body");
  if (raw.size() != count)
    throw ProtocolError(reader.field("body"), "expected " + std::to_string(count) + " entries, got " + std::to_string(raw.size()));
  std::vector<int> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    if (raw[i] < 0 || raw[i] >= static_cast<std::int64_t>(to_structure.size()))
      throw ProtocolError(reader.field("body") + "[" + std::to_string(i) + "]", "no such body");
    out[i] = to_structure[static_cast<std::size_t>(raw[i])];
  }
  return out;
}

void expect_role(const Reader& data, const std::string& role) {
  if (data.text("role") != role) throw ProtocolError(data.field("role"), "expected \"" + role + "\"");
}

}  // namespace

namespace {

template <class F>
void blame(const std::string& role, F&& parse) {
  try {
    parse();
  } catch (const ProtocolError& e) {
    throw protocol::PeerFailure(role, std::string("bad HELLO: ") + e.what());
  }
}

}  // namespace

Interface parse_hellos(const protocol::Message& fluid_hello, const protocol::Message& structure_hello) {
  Interface out;
  blame("structure", [&] {
  const Reader structure = structure_hello.reader();
  expect_role(structure, "structure");
  out.bodies = structure.texts("bodies");
  const Reader nodes = structure.map("nodes");
  out.nodes.position = vectors(nodes.array("position", {-1, 2}));
  std::vector<int> identity(out.bodies.size());
  for (std::size_t b = 0; b < identity.size(); ++b) identity[b] = static_cast<int>(b);
  out.nodes.body = body_indices(nodes, out.nodes.size(), identity);
  });
  blame("fluid", [&] {

  const Reader fluid = fluid_hello.reader();
  expect_role(fluid, "fluid");
  const std::vector<std::string> fluid_bodies = fluid.texts("bodies");
  std::vector<int> to_structure;
  for (const std::string& name : fluid_bodies) {
    auto it = std::find(out.bodies.begin(), out.bodies.end(), name);
    if (it == out.bodies.end()) throw ProtocolError(fluid.field("bodies"), "body '" + name + "' is not among the structure's bodies");
    to_structure.push_back(static_cast<int>(it - out.bodies.begin()));
  }
  const Reader points = fluid.map("points");
  out.points.position = vectors(points.array("position", {-1, 2}));
  const auto n = static_cast<std::int64_t>(out.points.size());
  out.points.normal = vectors(points.array("normal", {n, 2}));
  out.points.area = points.array("area", {n}).values;
  for (std::size_t j = 0; j < out.points.size(); ++j)
    if (!(out.points.area[j] >= 0.0) || !std::isfinite(out.points.area[j]))
      throw ProtocolError(points.field("area") + "[" + std::to_string(j) + "]", "must be finite and >= 0");
  out.points.body = body_indices(points, out.points.size(), to_structure);
  });
  return out;
}

NodalField nodal_field(const Reader& reader, const std::string& key, std::size_t nodes) {
  const FloatArray& a = reader.array(key, {static_cast<std::int64_t>(nodes), 3});
  for (double v : a.values)
    if (!std::isfinite(v)) throw ProtocolError(reader.field(key), "holds a value that is not finite");
  return Eigen::Map<const NodalField>(a.values.data(), static_cast<Eigen::Index>(nodes), 3);
}

FloatArray to_array(const NodalField& field) {
  return FloatArray({static_cast<std::uint64_t>(field.rows()), 3},
                    std::vector<double>(field.data(), field.data() + field.size()));
}

FloatArray to_array(const std::vector<Vec2>& vectors) {
  FloatArray out = FloatArray::zeros({vectors.size(), 2});
  for (std::size_t i = 0; i < vectors.size(); ++i) out.at(i, 0) = vectors[i].x(), out.at(i, 1) = vectors[i].y();
  return out;
}

}  // namespace mpsfem::coupler
