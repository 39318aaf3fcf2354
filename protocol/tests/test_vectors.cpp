// C++ side of the byte-level contract (the Python side is test_codec.py).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "mpsfem/protocol/message.hpp"

using namespace mpsfem::protocol;

namespace {

const std::filesystem::path kVectors = MPSFEM_VECTORS_DIR;

std::string read(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

}  // namespace

TEST(Vectors, ValidOnesRoundTripToTheSameBytes) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kVectors)) {
    if (entry.path().extension() != ".msgpack") continue;
    const std::string bytes = read(entry.path());
    EXPECT_EQ(encode(decode(bytes)), bytes) << entry.path().filename();
    ++count;
  }
  EXPECT_GE(count, 10);
}

TEST(Vectors, InvalidOnesAreRejectedNamingTheField) {
  std::ifstream expected(kVectors / "invalid" / "expected.txt");
  std::string line;
  int count = 0;
  while (std::getline(expected, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string name, field;
    words >> name >> field;
    try {
      decode(read(kVectors / "invalid" / (name + ".msgpack")));
      ADD_FAILURE() << name << " was accepted";
    } catch (const ProtocolError& e) {
      EXPECT_EQ(e.field(), field) << name << ": " << e.what();
    }
    ++count;
  }
  EXPECT_GE(count, 15);
}

TEST(Vectors, EncoderWritesTheCommittedAdvanceBytes) {
  // Built here from scratch, it must equal what the Python encoder committed.
  FloatArray position({3, 2}, {3.5 + 1e-4, 1.095 + 1e-4, 3.51 + 1e-4, 1.095 + 1e-4, 3.505 + 1e-4, 1.1 + 1e-4});
  FloatArray velocity({3, 2}, {0.0, 0.1, 0.0, 0.1, -0.0, 0.1});
  Message m{Type::Advance, 17, "coupler", Time{3, 2, 0, 1400000}, Map{{"position", position}, {"velocity", velocity}}};
  EXPECT_EQ(encode(m), read(kVectors / "advance_fluid.msgpack"));
}

TEST(Vectors, ScalarsVectorDecodesToTheRightKinds) {
  const Message m = decode(read(kVectors / "scalars.msgpack"));
  const Reader r = m.reader();
  EXPECT_EQ(r.integer("big"), std::int64_t{1} << 62);
  EXPECT_EQ(r.integer("neg"), -33);
  EXPECT_DOUBLE_EQ(r.number("pi"), 3.141592653589793);
  EXPECT_EQ(r.array("empty", {0, 2}).values.size(), 0u);
  EXPECT_EQ(r.map("nested").map("a").text("z"), "y");
  EXPECT_EQ(m.time.tick, std::int64_t{1} << 40);
  EXPECT_THROW(r.array("pi"), ProtocolError);
}

TEST(Reader, ErrorsNameTheField) {
  Message m{Type::Result, 0, "fluid", {}, Map{{"pressure", FloatArray({2}, {1.0, 2.0})}}};
  try {
    m.reader().array("pressure", {3});
    FAIL();
  } catch (const ProtocolError& e) {
    EXPECT_EQ(e.field(), "data.pressure");
    EXPECT_STREQ(e.what(), "data.pressure: expected shape [3], got [2]");
  }
  try {
    m.reader().number("dt");
    FAIL();
  } catch (const ProtocolError& e) {
    EXPECT_EQ(e.field(), "data.dt");
  }
}

TEST(Decoder, OversizedMessageIsRejectedNamingTheLimit) {
  const std::string bytes = read(kVectors / "hello_fluid.msgpack");
  DecodeLimits limits;
  limits.max_bytes = bytes.size() - 1;
  try {
    decode(bytes, limits);
    FAIL() << "accepted a message over the size limit";
  } catch (const ProtocolError& e) {
    EXPECT_EQ(e.field(), "message");
    EXPECT_NE(std::string(e.what()).find("exceed the limit"), std::string::npos) << e.what();
  }
}
