// Protocol messages and their msgpack encoding (protocol/SPEC.md is the contract).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "mpsfem/protocol/time_base.hpp"  // kSecondsPerTick: integer time, one tick a nanosecond
#include "mpsfem/protocol/value.hpp"

namespace mpsfem::protocol {

inline constexpr std::int64_t kProtocolVersion = 1;

enum class Type { Hello, Config, Advance, Result, Heartbeat, Abort, Bye };

const char* type_name(Type type);

// Integer time: windows and substeps line up exactly, with no float drift.
struct Time {
  std::int64_t window = 0;
  std::int64_t substep = 0;
  std::int64_t iter = 0;
  std::int64_t tick = 0;
  double seconds() const { return static_cast<double>(tick) * kSecondsPerTick; }
  bool operator==(const Time&) const = default;
};

struct Message {
  Type type = Type::Heartbeat;
  std::uint64_t seq = 0;
  std::string sender;
  Time time;
  Map data;

  Reader reader() const { return Reader(data, "data"); }
};

struct DecodeLimits {
  std::size_t max_bytes = std::size_t{1} << 30;  // 1 GiB
  std::size_t max_depth = 16;
  std::size_t max_items = std::size_t{1} << 24;  // elements of one msgpack array or map
};

// Canonical encoding: every map's keys in bytewise ascending order, integers in their
// shortest msgpack form, floats as float64. Two implementations agree to the byte.
std::string encode(const Message& message);

// Validates the whole envelope; throws ProtocolError naming the field at fault.
Message decode(std::string_view bytes, const DecodeLimits& limits = {});

}  // namespace mpsfem::protocol
