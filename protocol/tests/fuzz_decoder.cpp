// Feeds random and mutated messages to the decoder. Built with AddressSanitizer and
// UndefinedBehaviorSanitizer: a crash, a hang or a sanitizer report fails the run.
// Every input must either decode or raise ProtocolError; anything else is a bug.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <vector>

#include "mpsfem/protocol/message.hpp"

using namespace mpsfem::protocol;

namespace {

std::vector<std::string> seeds(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (entry.path().extension() != ".msgpack") continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    out.push_back(bytes.str());
  }
  return out;
}

std::string mutate(std::string s, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> byte(0, 255);
  const int edits = 1 + static_cast<int>(rng() % 8);
  for (int e = 0; e < edits; ++e) {
    const std::size_t at = s.empty() ? 0 : rng() % s.size();
    switch (rng() % 6) {
      case 0: if (!s.empty()) s[at] = static_cast<char>(byte(rng)); break;              // flip a byte
      case 1: s.insert(s.begin() + at, static_cast<char>(byte(rng))); break;           // insert
      case 2: if (!s.empty()) s.erase(at, 1 + rng() % 4); break;                        // delete
      case 3: s.resize(at); break;                                                      // truncate
      case 4: if (!s.empty()) s[at] = static_cast<char>(0xdc + rng() % 4); break;       // big container header
      case 5: { const std::size_t n = s.empty() ? 0 : rng() % s.size(); s += s.substr(n, 16); } break;  // splice
    }
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  const long count = argc > 1 ? std::atol(argv[1]) : 100000;
  const std::vector<std::string> corpus = seeds(MPSFEM_VECTORS_DIR);
  std::mt19937_64 rng(20261213);
  long decoded = 0, rejected = 0;
  const auto start = std::chrono::steady_clock::now();
  for (long i = 0; i < count; ++i) {
    std::string input;
    if (i % 10 == 0) {  // pure noise
      input.resize(rng() % 64);
      for (char& c : input) c = static_cast<char>(rng());
    } else {
      input = mutate(corpus[rng() % corpus.size()], rng);
    }
    try {
      const Message m = decode(input);
      (void)encode(m);
      ++decoded;
    } catch (const ProtocolError&) {
      ++rejected;
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("fuzz_decoder: %ld inputs (%ld decoded, %ld rejected with ProtocolError) in %.1f s; no crash\n", count,
              decoded, rejected, seconds);
  return 0;
}
