// Solver side. The I/O thread owns the DEALER socket: it stamps sequence numbers,
// encodes and sends what the solver queues, sends heartbeats, decodes what arrives
// and hands the solver everything but heartbeats. It also watches the coupler's
// heartbeats, so a dead coupler is noticed even while the solver is computing.
#include "mpsfem/protocol/participant.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <thread>
#include <variant>
#include <zmq.hpp>

namespace mpsfem::protocol {

namespace {

using Clock = std::chrono::steady_clock;

std::chrono::milliseconds millis(double seconds) {
  return std::chrono::milliseconds(static_cast<long long>(seconds * 1000.0));
}

struct Lost {
  std::string reason;
};
using Inbound = std::variant<Message, Lost, ProtocolError>;

}  // namespace

struct Participant::Impl {
  std::string role;
  Liveness liveness;
  zmq::context_t context{1};
  zmq::socket_t wake_sender{context, zmq::socket_type::pair};
  std::mutex mutex;
  std::condition_variable arrived;
  std::deque<Message> outbox;
  std::deque<Inbound> inbox;
  bool stopping = false;
  std::thread io;

  Impl(const std::string& endpoint, std::string role_, Liveness liveness_)
      : role(std::move(role_)), liveness(liveness_) {
    const std::string wake_address = "inproc://wake-" + std::to_string(reinterpret_cast<std::uintptr_t>(this));
    wake_sender.bind(wake_address);
    zmq::socket_t dealer(context, zmq::socket_type::dealer);
    dealer.set(zmq::sockopt::routing_id, role);
    dealer.set(zmq::sockopt::linger, 500);
    dealer.connect(endpoint);
    io = std::thread([this, wake_address, d = std::move(dealer)]() mutable { run(std::move(d), wake_address); });
  }

  ~Impl() {
    {
      std::lock_guard lock(mutex);
      stopping = true;
    }
    wake();
    io.join();
  }

  void wake() { wake_sender.send(zmq::buffer("w", 1), zmq::send_flags::dontwait); }

  void push_inbound(Inbound item) {
    {
      std::lock_guard lock(mutex);
      inbox.push_back(std::move(item));
    }
    arrived.notify_one();
  }

  void run(zmq::socket_t dealer, const std::string& wake_address) {
    zmq::socket_t wake_receiver(context, zmq::socket_type::pair);
    wake_receiver.connect(wake_address);
    std::uint64_t seq = 0;
    auto send = [&](Message m) {
      m.seq = seq++;
      m.sender = role;
      const std::string bytes = encode(m);
      dealer.send(zmq::buffer(bytes), zmq::send_flags::none);
    };
    Clock::time_point last_heard = Clock::now(), next_beat = Clock::now();
    bool reported_lost = false;
    while (true) {
      std::vector<Message> to_send;
      bool stop;
      {
        std::lock_guard lock(mutex);
        to_send.assign(std::make_move_iterator(outbox.begin()), std::make_move_iterator(outbox.end()));
        outbox.clear();
        stop = stopping;
      }
      for (Message& m : to_send) send(std::move(m));
      if (stop) return;

      const auto now = Clock::now();
      if (now >= next_beat) {
        send(Message{Type::Heartbeat, 0, "", {}, {}});
        next_beat = now + millis(liveness.heartbeat_s);
      }
      if (!reported_lost && now - last_heard > millis(liveness.silence_s)) {
        reported_lost = true;
        char reason[96];
        std::snprintf(reason, sizeof reason, "coupler silent for %.1f s (killed or hung)", liveness.silence_s);
        push_inbound(Lost{reason});
      }

      zmq::pollitem_t items[] = {{dealer.handle(), 0, ZMQ_POLLIN, 0}, {wake_receiver.handle(), 0, ZMQ_POLLIN, 0}};
      const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(next_beat - Clock::now());
      zmq::poll(items, 2, std::max(wait, std::chrono::milliseconds(0)));
      if (items[1].revents & ZMQ_POLLIN) {
        zmq::message_t discard;
        while (wake_receiver.recv(discard, zmq::recv_flags::dontwait)) {
        }
      }
      if (items[0].revents & ZMQ_POLLIN) {
        zmq::message_t frame;
        while (dealer.recv(frame, zmq::recv_flags::dontwait)) {
          last_heard = Clock::now();
          try {
            Message m = decode(std::string_view(static_cast<const char*>(frame.data()), frame.size()));
            if (m.type != Type::Heartbeat) push_inbound(std::move(m));
          } catch (const ProtocolError& e) {
            push_inbound(e);
          }
        }
      }
    }
  }
};

Participant::Participant(const std::string& endpoint, const std::string& role, Liveness liveness)
    : impl_(std::make_unique<Impl>(endpoint, role, liveness)) {}

Participant::~Participant() = default;

const std::string& Participant::role() const { return impl_->role; }

void Participant::send(Type type, const Time& time, Map data) {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->outbox.push_back(Message{type, 0, "", time, std::move(data)});
  }
  impl_->wake();
}

Message Participant::receive() {
  Inbound item;
  {
    std::unique_lock lock(impl_->mutex);
    impl_->arrived.wait(lock, [&] { return !impl_->inbox.empty(); });
    item = std::move(impl_->inbox.front());
    impl_->inbox.pop_front();
  }
  if (auto* lost = std::get_if<Lost>(&item)) throw PeerLost(lost->reason);
  if (auto* error = std::get_if<ProtocolError>(&item)) throw *error;
  Message message = std::move(std::get<Message>(item));
  if (message.type == Type::Abort) {
    const auto& reason = message.data.count("reason") && message.data.at("reason").is<std::string>()
                             ? message.data.at("reason").as<std::string>()
                             : std::string("no reason given");
    throw PeerLost("aborted by the coupler: " + reason);
  }
  return message;
}

void Solver::repeat_window() {
  throw ProtocolError("time.iter", "this solver cannot repeat a window (implicit coupling): run it with [coupling] "
                                   "scheme = \"staggered\"");
}

namespace {

// Which window and iteration the ADVANCEs are in; tells the solver when a window starts,
// is repeated or is accepted (SPEC.md, "Repeated windows").
class WindowTracker {
 public:
  explicit WindowTracker(Solver& solver) : solver_(solver) {}

  void before(const Message& advance) {
    const Time& t = advance.time;
    if (t.window != window_) {
      if (t.window < window_)
        throw ProtocolError("time.window", "= " + std::to_string(t.window) + ": window " + std::to_string(window_) +
                                               " was already under way (windows only go forward)");
      if (t.iter != 0 && t.substep != 0)  // the structure (substep 0) never sees a pass the fluid could not take
        throw ProtocolError("time.iter", "= " + std::to_string(t.iter) + ": a new window (" + std::to_string(t.window) +
                                             ") starts at iteration 0");
      if (started_) solver_.accept_window();
      solver_.begin_window();
      started_ = true;
      window_ = t.window, iter_ = 0;
    } else if (t.iter != iter_) {
      // Later passes may skip numbers: a pass the fluid could not take never reaches the structure.
      if (t.iter < iter_)
        throw ProtocolError("time.iter", "= " + std::to_string(t.iter) + " in window " + std::to_string(window_) +
                                             ": expected " + std::to_string(iter_) + " or later (iterations only go forward)");
      if (t.substep > 1)
        throw ProtocolError("time.substep", "= " + std::to_string(t.substep) + ": a repeated window starts at substep 1");
      solver_.repeat_window();
      iter_ = t.iter;
    }
  }

  // BYE: the last window is final.
  void at_end() {
    if (started_) solver_.accept_window();
  }

 private:
  Solver& solver_;
  bool started_ = false;
  std::int64_t window_ = 0, iter_ = 0;
};

}  // namespace

int serve(const std::string& endpoint, const std::string& role, Solver& solver, Liveness liveness) {
  Participant participant(endpoint, role, liveness);
  auto fail = [&](const std::string& what) {
    std::fprintf(stderr, "%s: %s\n", role.c_str(), what.c_str());
    return 3;
  };
  try {
    participant.send(Type::Hello, {}, solver.hello());
    const Message config = participant.receive();
    if (config.type != Type::Config)
      throw ProtocolError("type", std::string("expected CONFIG after HELLO, got ") + type_name(config.type));
    if (std::optional<Map> initial = solver.configure(config)) participant.send(Type::Result, config.time, std::move(*initial));
    WindowTracker windows(solver);
    while (true) {
      const Message message = participant.receive();
      if (message.type == Type::Bye) {
        windows.at_end();
        solver.finish();
        participant.send(Type::Bye, message.time);
        return 0;
      }
      if (message.type != Type::Advance)
        throw ProtocolError("type", std::string("expected ADVANCE or BYE, got ") + type_name(message.type));
      windows.before(message);
      Map result;
      try {
        result = solver.advance(message);
      } catch (const StepFailed& e) {
        result = Map{{"failed", std::string(e.what())}};
      }
      participant.send(Type::Result, message.time, std::move(result));
    }
  } catch (const PeerLost& e) {
    return fail(e.what());
  } catch (const ProtocolError& e) {
    participant.send(Type::Abort, {}, Map{{"reason", std::string("malformed message from the coupler: ") + e.what()}});
    return fail(std::string("malformed message from the coupler: ") + e.what());
  } catch (const std::exception& e) {
    // The solver itself failed (diverged, bad input): tell the coupler why before leaving.
    participant.send(Type::Abort, {}, Map{{"reason", std::string(e.what())}});
    return fail(e.what());
  }
}

}  // namespace mpsfem::protocol
