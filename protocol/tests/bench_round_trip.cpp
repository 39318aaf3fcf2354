// Round-trip time of one ADVANCE/RESULT exchange on loopback between the coupler's
// Hub and a solver's Participant in another process, for several interface sizes.
// Usage: bench_round_trip [exchanges per size (default 2000)]
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <vector>

#include "mpsfem/protocol/hub.hpp"
#include "mpsfem/protocol/participant.hpp"

using namespace mpsfem::protocol;

namespace {

// The solver side: answers each ADVANCE with a pressure per point.
class Echo : public Solver {
 public:
  Map hello() override { return {{"role", "fluid"}}; }
  std::optional<Map> configure(const Message&) override { return std::nullopt; }
  Map advance(const Message& m) override {
    const FloatArray& position = m.reader().array("position", {-1, 2});
    return {{"pressure", FloatArray::zeros({position.rows()})}};
  }
};

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
  const int exchanges = argc > 1 ? std::atoi(argv[1]) : 2000;
  Hub hub("tcp://127.0.0.1:*", {"fluid"}, Liveness{});
  const std::string endpoint = hub.endpoint();
  const pid_t child = fork();
  if (child == 0) {
    Echo echo;
    _exit(serve(endpoint, "fluid", echo));
  }
  hub.gather_hellos();
  hub.send("fluid", Type::Config, {});
  std::printf("ADVANCE/RESULT round trip on loopback, %d exchanges per size (median, 90th, 99th percentile)\n", exchanges);
  std::printf("%10s %12s %12s %12s %12s\n", "points", "bytes out", "median us", "p90 us", "p99 us");
  std::int64_t tick = 0;
  for (std::uint64_t points : {0u, 300u, 3000u, 30000u}) {
    const FloatArray position = FloatArray::zeros({points, 2}), velocity = position;
    const std::size_t bytes = encode(Message{Type::Advance, 0, "coupler", {}, {{"position", position}, {"velocity", velocity}}}).size();
    std::vector<double> micros;
    for (int i = 0; i < exchanges + 50; ++i) {
      const Time time{1, 1, 0, ++tick};
      const auto start = std::chrono::steady_clock::now();
      hub.send("fluid", Type::Advance, time, {{"position", position}, {"velocity", velocity}});
      const Message result = hub.receive("fluid");
      const auto stop = std::chrono::steady_clock::now();
      if (i >= 50) micros.push_back(std::chrono::duration<double, std::micro>(stop - start).count());  // after warm-up
      (void)result;
    }
    std::printf("%10llu %12zu %12.1f %12.1f %12.1f\n", static_cast<unsigned long long>(points), bytes,
                percentile(micros, 0.5), percentile(micros, 0.9), percentile(micros, 0.99));
  }
  hub.say_goodbye({});
  int status = 0;
  waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}
