#include "mpsfem/protocol/value.hpp"

#include <numeric>

namespace mpsfem::protocol {

namespace {

std::uint64_t element_count(const std::vector<std::uint64_t>& shape) {
  return std::accumulate(shape.begin(), shape.end(), std::uint64_t{1}, std::multiplies<>());
}

std::string describe_shape(const std::vector<std::uint64_t>& shape) {
  std::string out = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) out += (i ? ", " : "") + std::to_string(shape[i]);
  return out + "]";
}

std::string describe_shape(const std::vector<std::int64_t>& shape) {
  std::string out = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) out += (i ? ", " : "") + (shape[i] < 0 ? std::string("*") : std::to_string(shape[i]));
  return out + "]";
}

}  // namespace

FloatArray::FloatArray(std::vector<std::uint64_t> shape_, std::vector<double> values_)
    : shape(std::move(shape_)), values(std::move(values_)) {
  if (element_count(shape) != values.size())
    throw std::invalid_argument("FloatArray: shape " + describe_shape(shape) + " does not hold " +
                                std::to_string(values.size()) + " values");
}

FloatArray FloatArray::zeros(std::vector<std::uint64_t> shape_) {
  const std::uint64_t n = element_count(shape_);
  return FloatArray(std::move(shape_), std::vector<double>(n, 0.0));
}

const char* Value::kind() const {
  static constexpr const char* names[] = {"nil", "bool", "int", "float", "str", "array", "list", "map"};
  return names[v_.index()];
}

const Value& Reader::get(const std::string& key, const char* expected) const {
  auto it = map_.find(key);
  if (it == map_.end()) throw ProtocolError(field(key), std::string("missing (expected ") + expected + ")");
  return it->second;
}

std::int64_t Reader::integer(const std::string& key) const {
  const Value& v = get(key, "an integer");
  if (!v.is<std::int64_t>()) throw ProtocolError(field(key), std::string("expected an integer, got ") + v.kind());
  return v.as<std::int64_t>();
}

double Reader::number(const std::string& key) const {
  const Value& v = get(key, "a number");
  if (v.is<double>()) return v.as<double>();
  if (v.is<std::int64_t>()) return static_cast<double>(v.as<std::int64_t>());
  throw ProtocolError(field(key), std::string("expected a number, got ") + v.kind());
}

const std::string& Reader::text(const std::string& key) const {
  const Value& v = get(key, "a string");
  if (!v.is<std::string>()) throw ProtocolError(field(key), std::string("expected a string, got ") + v.kind());
  return v.as<std::string>();
}

namespace {

// A list whose items all hold a T; `what` names one item ("a string") for the errors.
template <class T>
std::vector<T> list_of(const Value& v, const std::string& field, const char* what) {
  if (!v.is<List>()) throw ProtocolError(field, std::string("expected a list of values, each ") + what + ", got " + v.kind());
  std::vector<T> out;
  for (std::size_t i = 0; i < v.as<List>().size(); ++i) {
    const Value& item = v.as<List>()[i];
    if (!item.is<T>()) throw ProtocolError(field + "[" + std::to_string(i) + "]", std::string("expected ") + what + ", got " + item.kind());
    out.push_back(item.as<T>());
  }
  return out;
}

}  // namespace

std::vector<std::string> Reader::texts(const std::string& key) const {
  return list_of<std::string>(get(key, "a list of strings"), field(key), "a string");
}

std::vector<std::int64_t> Reader::integers(const std::string& key) const {
  return list_of<std::int64_t>(get(key, "a list of integers"), field(key), "an integer");
}

const FloatArray& Reader::array(const std::string& key, const std::vector<std::int64_t>& shape) const {
  const Value& v = get(key, "a float64 array");
  if (!v.is<FloatArray>()) throw ProtocolError(field(key), std::string("expected a float64 array, got ") + v.kind());
  const FloatArray& a = v.as<FloatArray>();
  if (shape.empty()) return a;
  bool match = a.shape.size() == shape.size();
  for (std::size_t i = 0; match && i < shape.size(); ++i)
    match = shape[i] < 0 || a.shape[i] == static_cast<std::uint64_t>(shape[i]);
  if (!match)
    throw ProtocolError(field(key), "expected shape " + describe_shape(shape) + ", got " + describe_shape(a.shape));
  return a;
}

Reader Reader::map(const std::string& key) const {
  const Value& v = get(key, "a map");
  if (!v.is<Map>()) throw ProtocolError(field(key), std::string("expected a map, got ") + v.kind());
  return Reader(v.as<Map>(), field(key));
}

}  // namespace mpsfem::protocol
