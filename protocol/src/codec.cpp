// msgpack encoding of messages. The encoder writes the canonical form of SPEC.md
// (sorted map keys, shortest integers, float64); the decoder accepts any key order
// but checks every field and bounds every size by the message's own length, so a
// hostile length prefix cannot make it allocate more than the message could hold.
#include <bit>
#include <cstring>
#include <limits>
#include <msgpack.hpp>

#include "mpsfem/protocol/message.hpp"

static_assert(std::endian::native == std::endian::little, "the float64 arrays are copied as little-endian bytes");

namespace mpsfem::protocol {

namespace {

constexpr std::pair<Type, const char*> kTypeNames[] = {
    {Type::Hello, "HELLO"},         {Type::Config, "CONFIG"}, {Type::Advance, "ADVANCE"}, {Type::Result, "RESULT"},
    {Type::Heartbeat, "HEARTBEAT"}, {Type::Abort, "ABORT"},   {Type::Bye, "BYE"},
};

using Packer = msgpack::packer<msgpack::sbuffer>;

void pack_string(Packer& pk, const std::string& s) {
  pk.pack_str(static_cast<std::uint32_t>(s.size()));
  pk.pack_str_body(s.data(), static_cast<std::uint32_t>(s.size()));
}

// msgpack-c packs a double with an integral value as an integer; the protocol keeps
// every float a float64 (type byte 0xcb, big-endian), so it is written by hand.
void pack_float64(msgpack::sbuffer& buffer, double d) {
  const std::uint64_t bits = __builtin_bswap64(std::bit_cast<std::uint64_t>(d));  // std::byteswap is C++23
  buffer.write("\xcb", 1);
  buffer.write(reinterpret_cast<const char*>(&bits), sizeof bits);
}

void pack_value(Packer& pk, msgpack::sbuffer& buffer, const Value& value);

void pack_array(Packer& pk, const FloatArray& a) {
  pk.pack_map(2);
  pack_string(pk, "f64le");
  const auto bytes = static_cast<std::uint32_t>(a.values.size() * sizeof(double));
  pk.pack_bin(bytes);
  pk.pack_bin_body(reinterpret_cast<const char*>(a.values.data()), bytes);
  pack_string(pk, "shape");
  pk.pack_array(static_cast<std::uint32_t>(a.shape.size()));
  for (std::uint64_t extent : a.shape) pk.pack_uint64(extent);
}

void pack_map(Packer& pk, msgpack::sbuffer& buffer, const Map& map) {
  pk.pack_map(static_cast<std::uint32_t>(map.size()));
  for (const auto& [key, value] : map) {  // std::map iterates in bytewise key order
    pack_string(pk, key);
    pack_value(pk, buffer, value);
  }
}

void pack_value(Packer& pk, msgpack::sbuffer& buffer, const Value& value) {
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::monostate>) pk.pack_nil();
        else if constexpr (std::is_same_v<T, bool>) v ? pk.pack_true() : pk.pack_false();
        else if constexpr (std::is_same_v<T, std::int64_t>) pk.pack_int64(v);
        else if constexpr (std::is_same_v<T, double>) pack_float64(buffer, v);
        else if constexpr (std::is_same_v<T, std::string>) pack_string(pk, v);
        else if constexpr (std::is_same_v<T, FloatArray>) pack_array(pk, v);
        else if constexpr (std::is_same_v<T, List>) {
          pk.pack_array(static_cast<std::uint32_t>(v.size()));
          for (const Value& item : v) pack_value(pk, buffer, item);
        } else pack_map(pk, buffer, v);
      },
      value.variant());
}

std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

std::string key_of(const msgpack::object& key, const std::string& path) {
  if (key.type != msgpack::type::STR) throw ProtocolError(path, "map keys must be strings");
  return std::string(key.via.str.ptr, key.via.str.size);
}

std::int64_t to_integer(const msgpack::object& o, const std::string& path) {
  if (o.type == msgpack::type::NEGATIVE_INTEGER) return o.via.i64;
  if (o.type == msgpack::type::POSITIVE_INTEGER) {
    if (o.via.u64 > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      throw ProtocolError(path, "integer out of range");
    return static_cast<std::int64_t>(o.via.u64);
  }
  throw ProtocolError(path, "expected an integer");
}

FloatArray to_float_array(const msgpack::object& data, const msgpack::object& shape, const std::string& path) {
  if (data.type != msgpack::type::BIN) throw ProtocolError(join(path, "f64le"), "expected bin");
  if (shape.type != msgpack::type::ARRAY) throw ProtocolError(join(path, "shape"), "expected an array of extents");
  FloatArray out;
  std::uint64_t count = 1;
  for (std::uint32_t i = 0; i < shape.via.array.size; ++i) {
    const std::string item = join(path, "shape") + "[" + std::to_string(i) + "]";
    const std::int64_t extent = to_integer(shape.via.array.ptr[i], item);
    if (extent < 0) throw ProtocolError(item, "negative extent");
    if (extent != 0 && count > std::numeric_limits<std::uint64_t>::max() / sizeof(double) / static_cast<std::uint64_t>(extent))
      throw ProtocolError(join(path, "shape"), "too many elements");
    count *= static_cast<std::uint64_t>(extent);
    out.shape.push_back(static_cast<std::uint64_t>(extent));
  }
  if (count * sizeof(double) != data.via.bin.size)
    throw ProtocolError(join(path, "f64le"), std::to_string(data.via.bin.size) + " bytes do not hold " +
                                                 std::to_string(count) + " float64 values of the given shape");
  out.values.resize(count);
  if (count) std::memcpy(out.values.data(), data.via.bin.ptr, data.via.bin.size);
  return out;
}

// Scalars; containers are handled by to_data_value.
Value to_scalar(const msgpack::object& o, const std::string& path) {
  switch (o.type) {
    case msgpack::type::NIL: return Value();
    case msgpack::type::BOOLEAN: return Value(o.via.boolean);
    case msgpack::type::POSITIVE_INTEGER:
    case msgpack::type::NEGATIVE_INTEGER: return Value(to_integer(o, path));
    case msgpack::type::FLOAT32:
    case msgpack::type::FLOAT64: return Value(o.via.f64);
    case msgpack::type::STR: return Value(std::string(o.via.str.ptr, o.via.str.size));
    case msgpack::type::BIN: throw ProtocolError(path, "bin is only allowed as the f64le part of an array");
    default: throw ProtocolError(path, "unsupported msgpack type (ext)");
  }
}

// An array travels as a map with exactly the keys f64le and shape.
bool is_float_array(const msgpack::object& o) {
  if (o.type != msgpack::type::MAP || o.via.map.size != 2) return false;
  bool has_data = false, has_shape = false;
  for (std::uint32_t i = 0; i < 2; ++i) {
    const msgpack::object& k = o.via.map.ptr[i].key;
    if (k.type != msgpack::type::STR) return false;
    const std::string_view name(k.via.str.ptr, k.via.str.size);
    has_data |= name == "f64le";
    has_shape |= name == "shape";
  }
  return has_data && has_shape;
}

Value to_data_value(const msgpack::object& o, const std::string& path, std::size_t depth, const DecodeLimits& limits);

Map to_data_map(const msgpack::object& o, const std::string& path, std::size_t depth, const DecodeLimits& limits) {
  if (o.type != msgpack::type::MAP) throw ProtocolError(path, "expected a map");
  Map map;
  for (std::uint32_t i = 0; i < o.via.map.size; ++i) {
    const std::string key = key_of(o.via.map.ptr[i].key, path);
    if (map.count(key)) throw ProtocolError(join(path, key), "duplicate key");
    map.emplace(key, to_data_value(o.via.map.ptr[i].val, join(path, key), depth + 1, limits));
  }
  return map;
}

Value to_data_value(const msgpack::object& o, const std::string& path, std::size_t depth, const DecodeLimits& limits) {
  if (depth > limits.max_depth) throw ProtocolError(path, "nested too deeply");
  if (is_float_array(o)) {
    const msgpack::object_kv* kv = o.via.map.ptr;
    const bool data_first = std::string_view(kv[0].key.via.str.ptr, kv[0].key.via.str.size) == "f64le";
    return Value(to_float_array(data_first ? kv[0].val : kv[1].val, data_first ? kv[1].val : kv[0].val, path));
  }
  if (o.type == msgpack::type::MAP) return Value(to_data_map(o, path, depth, limits));
  if (o.type == msgpack::type::ARRAY) {
    List list;
    list.reserve(o.via.array.size);
    for (std::uint32_t i = 0; i < o.via.array.size; ++i)
      list.push_back(to_data_value(o.via.array.ptr[i], path + "[" + std::to_string(i) + "]", depth + 1, limits));
    return Value(std::move(list));
  }
  return to_scalar(o, path);
}

const msgpack::object& field(const std::map<std::string, const msgpack::object*>& fields, const std::string& name) {
  auto it = fields.find(name);
  if (it == fields.end()) throw ProtocolError(name, "missing");
  return *it->second;
}

Type to_type(const msgpack::object& o) {
  if (o.type != msgpack::type::STR) throw ProtocolError("type", "expected a string");
  const std::string_view name(o.via.str.ptr, o.via.str.size);
  for (const auto& [type, type_str] : kTypeNames)
    if (name == type_str) return type;
  throw ProtocolError("type", "unknown message type '" + std::string(name.substr(0, 40)) + "'");
}

Time to_time(const msgpack::object& o) {
  if (o.type != msgpack::type::MAP) throw ProtocolError("time", "expected a map");
  std::map<std::string, const msgpack::object*> parts;
  for (std::uint32_t i = 0; i < o.via.map.size; ++i) {
    const std::string key = key_of(o.via.map.ptr[i].key, "time");
    if (!parts.emplace(key, &o.via.map.ptr[i].val).second) throw ProtocolError("time." + key, "duplicate key");
  }
  Time t;
  const std::pair<const char*, std::int64_t*> slots[] = {
      {"window", &t.window}, {"substep", &t.substep}, {"iter", &t.iter}, {"tick", &t.tick}};
  for (const auto& [name, slot] : slots) {
    auto it = parts.find(name);
    if (it == parts.end()) throw ProtocolError(std::string("time.") + name, "missing");
    *slot = to_integer(*it->second, std::string("time.") + name);
    if (*slot < 0) throw ProtocolError(std::string("time.") + name, "must not be negative");
    parts.erase(it);
  }
  if (!parts.empty()) throw ProtocolError("time." + parts.begin()->first, "unknown field");
  return t;
}

}  // namespace

const char* type_name(Type type) {
  for (const auto& [t, name] : kTypeNames)
    if (t == type) return name;
  return "?";
}

std::string encode(const Message& message) {
  msgpack::sbuffer buffer;
  Packer pk(buffer);
  pk.pack_map(6);  // keys in bytewise order: data, proto, sender, seq, time, type
  pack_string(pk, "data");
  pack_map(pk, buffer, message.data);
  pack_string(pk, "proto");
  pk.pack_int64(kProtocolVersion);
  pack_string(pk, "sender");
  pack_string(pk, message.sender);
  pack_string(pk, "seq");
  pk.pack_uint64(message.seq);
  pack_string(pk, "time");
  pk.pack_map(4);  // iter, substep, tick, window
  pack_string(pk, "iter");
  pk.pack_int64(message.time.iter);
  pack_string(pk, "substep");
  pk.pack_int64(message.time.substep);
  pack_string(pk, "tick");
  pk.pack_int64(message.time.tick);
  pack_string(pk, "window");
  pk.pack_int64(message.time.window);
  pack_string(pk, "type");
  pack_string(pk, type_name(message.type));
  return std::string(buffer.data(), buffer.size());
}

Message decode(std::string_view bytes, const DecodeLimits& limits) {
  if (bytes.size() > limits.max_bytes)
    throw ProtocolError("message", std::to_string(bytes.size()) + " bytes exceed the limit of " +
                                       std::to_string(limits.max_bytes));
  // No container can hold more items than the message has bytes.
  const std::size_t items = std::min(limits.max_items, bytes.size());
  const msgpack::unpack_limit unpack_limit(items, items, bytes.size(), bytes.size(), bytes.size(), limits.max_depth + 4);
  msgpack::object_handle handle;
  std::size_t offset = 0;
  try {
    handle = msgpack::unpack(bytes.data(), bytes.size(), offset, nullptr, nullptr, unpack_limit);
  } catch (const msgpack::insufficient_bytes&) {
    throw ProtocolError("message", "truncated (" + std::to_string(bytes.size()) + " bytes)");
  } catch (const msgpack::size_overflow& e) {
    throw ProtocolError("message", std::string("a size exceeds what the message can hold (") + e.what() + ")");
  } catch (const std::exception& e) {
    throw ProtocolError("message", std::string("not msgpack: ") + e.what());
  }
  if (offset != bytes.size())
    throw ProtocolError("message", std::to_string(bytes.size() - offset) + " trailing bytes after the message");

  const msgpack::object& top = handle.get();
  if (top.type != msgpack::type::MAP) throw ProtocolError("message", "expected a map");
  std::map<std::string, const msgpack::object*> fields;
  for (std::uint32_t i = 0; i < top.via.map.size; ++i) {
    const std::string key = key_of(top.via.map.ptr[i].key, "message");
    if (!fields.emplace(key, &top.via.map.ptr[i].val).second) throw ProtocolError(key, "duplicate key");
  }
  // The version comes first: a peer of another version gets that reason, not a field error.
  const std::int64_t version = to_integer(field(fields, "proto"), "proto");
  if (version != kProtocolVersion)
    throw ProtocolError("proto", "version " + std::to_string(version) + " is not supported (this peer speaks " +
                                     std::to_string(kProtocolVersion) + ")");
  for (const auto& [key, value] : fields)
    if (key != "proto" && key != "type" && key != "seq" && key != "sender" && key != "time" && key != "data")
      throw ProtocolError(key, "unknown field");

  Message message;
  message.type = to_type(field(fields, "type"));
  const std::int64_t seq = to_integer(field(fields, "seq"), "seq");
  if (seq < 0) throw ProtocolError("seq", "must not be negative");
  message.seq = static_cast<std::uint64_t>(seq);
  const msgpack::object& sender = field(fields, "sender");
  if (sender.type != msgpack::type::STR) throw ProtocolError("sender", "expected a string");
  message.sender.assign(sender.via.str.ptr, sender.via.str.size);
  message.time = to_time(field(fields, "time"));
  message.data = to_data_map(field(fields, "data"), "data", 1, limits);
  return message;
}

}  // namespace mpsfem::protocol
