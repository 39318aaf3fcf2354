// The data carried by protocol messages: a small msgpack-shaped value tree whose
// float arrays keep their shape. Readers give errors that name the field at fault.
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace mpsfem::protocol {

// A bad message: `field` is the dotted path of the offending field ("data.pressure").
class ProtocolError : public std::runtime_error {
 public:
  ProtocolError(std::string field, const std::string& reason)
      : std::runtime_error(field + ": " + reason), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

// Row-major float64 array with its shape; travels as {"f64le": bin, "shape": [..]}.
struct FloatArray {
  std::vector<std::uint64_t> shape;
  std::vector<double> values;

  FloatArray() = default;
  FloatArray(std::vector<std::uint64_t> shape_, std::vector<double> values_);
  static FloatArray zeros(std::vector<std::uint64_t> shape_);
  std::size_t rows() const { return shape.empty() ? 1 : shape[0]; }
  // Element (i, j) of a 2-D array.
  double& at(std::size_t i, std::size_t j) { return values[i * shape[1] + j]; }
  double at(std::size_t i, std::size_t j) const { return values[i * shape[1] + j]; }
  bool operator==(const FloatArray&) const = default;
};

class Value;
using Map = std::map<std::string, Value>;
using List = std::vector<Value>;

class Value {
 public:
  using Variant = std::variant<std::monostate, bool, std::int64_t, double, std::string, FloatArray, List, Map>;

  Value() = default;
  Value(bool b) : v_(b) {}
  Value(int i) : v_(static_cast<std::int64_t>(i)) {}
  Value(std::int64_t i) : v_(i) {}
  Value(std::uint64_t i) : v_(static_cast<std::int64_t>(i)) {}
  Value(double d) : v_(d) {}
  Value(const char* s) : v_(std::string(s)) {}
  Value(std::string s) : v_(std::move(s)) {}
  Value(FloatArray a) : v_(std::move(a)) {}
  Value(List l) : v_(std::move(l)) {}
  Value(Map m) : v_(std::move(m)) {}

  const Variant& variant() const { return v_; }
  template <class T> bool is() const { return std::holds_alternative<T>(v_); }
  template <class T> const T& as() const { return std::get<T>(v_); }
  const char* kind() const;  // "nil", "bool", "int", "float", "str", "array", "list", "map"
  bool operator==(const Value&) const = default;

 private:
  Variant v_;
};

// Typed, path-aware access to a map: every failure throws a ProtocolError naming the field.
class Reader {
 public:
  Reader(const Map& map, std::string path) : map_(map), path_(std::move(path)) {}

  bool has(const std::string& key) const { return map_.count(key) != 0; }
  std::int64_t integer(const std::string& key) const;
  double number(const std::string& key) const;  // float or int
  const std::string& text(const std::string& key) const;
  std::vector<std::string> texts(const std::string& key) const;
  std::vector<std::int64_t> integers(const std::string& key) const;
  // `shape` entries of -1 match any extent; an empty `shape` accepts any shape.
  const FloatArray& array(const std::string& key, const std::vector<std::int64_t>& shape = {}) const;
  Reader map(const std::string& key) const;
  std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

 private:
  const Value& get(const std::string& key, const char* expected) const;
  const Map& map_;
  std::string path_;
};

}  // namespace mpsfem::protocol
