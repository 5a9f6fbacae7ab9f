#include "drivers/can/virtual_can_bus.h"

#include <algorithm>
#include <condition_variable>
#include <mutex>
#include <random>
#include <span>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "runtime/clock/ring_buffer.h"

namespace anguilla::can {

namespace {

struct PendingFrame {
  CanFrame frame;
  Nanoseconds deliver_at;
};

struct Endpoint {
  std::string name;
  std::vector<CanFilter> filters;
  RingBuffer<PendingFrame> queue;  ///< no allocation once it has held its longest backlog

  bool accepts(const CanFrame& f) const {
    if (f.is_error || filters.empty()) return true;
    return std::any_of(filters.begin(), filters.end(),
                       [&](const CanFilter& k) { return k.matches(f); });
  }
};

void check_options(const VirtualCanBusOptions& o) {
  if (!(o.loss_probability >= 0.0 && o.loss_probability <= 1.0))
    throw std::invalid_argument(
        fmt::format("VirtualCanBus: loss probability {} not in [0, 1]", o.loss_probability));
  if (o.delay.count() < 0)
    throw std::invalid_argument(
        fmt::format("VirtualCanBus: delay {} ns must be >= 0", o.delay.count()));
}

}  // namespace

struct VirtualCanBus::State {
  const Clock& clock;
  VirtualCanBusOptions options;
  std::mt19937_64 rng;
  std::mutex mutex;
  std::condition_variable delivered;
  std::vector<std::shared_ptr<Endpoint>> endpoints;
  std::uint64_t sent = 0;
  std::uint64_t lost = 0;

  State(const Clock& c, VirtualCanBusOptions o) : clock(c), options(o), rng(o.seed) {}
};

namespace {

class VirtualEndpoint final : public CanChannel {
 public:
  VirtualEndpoint(std::shared_ptr<VirtualCanBus::State> bus, std::shared_ptr<Endpoint> self)
      : bus_(std::move(bus)), self_(std::move(self)) {}

  ~VirtualEndpoint() override {
    std::lock_guard lock(bus_->mutex);
    auto& eps = bus_->endpoints;
    eps.erase(std::remove(eps.begin(), eps.end(), self_), eps.end());
  }

  bool send(const CanFrame& frame) override { return send_batch(std::span(&frame, 1)) == 1; }

  // One lock and one wake-up of the receivers per batch: a control cycle's frames (SYNC,
  // RPDOs, heartbeat) cost one futex call instead of one each (measured: several us each on
  // a real-time run, where the simulated driver's thread waits on the bus).
  std::size_t send_batch(std::span<const CanFrame> frames) override {
    std::size_t n = 0;
    {
      std::lock_guard lock(bus_->mutex);
      for (; n < frames.size(); ++n) {
        const CanFrame& frame = frames[n];
        try {
          frame.validate();
        } catch (const std::invalid_argument& e) {
          last_error_ = e.what();
          break;
        }
        if (frame.is_error) {
          last_error_ = "error frames are reported by controllers, not sent";
          break;
        }
        ++bus_->sent;
        if (bus_->options.loss_probability > 0.0 &&
            std::uniform_real_distribution<double>(0.0, 1.0)(bus_->rng) <
                bus_->options.loss_probability) {
          ++bus_->lost;
          continue;  // lost on the wire: the sender cannot tell
        }
        const Nanoseconds at = bus_->clock.now() + bus_->options.delay;
        for (auto& ep : bus_->endpoints)
          if (ep != self_ && ep->accepts(frame)) ep->queue.push_back({frame, at});
      }
      if (n == frames.size()) last_error_.clear();
    }
    if (n > 0) bus_->delivered.notify_all();
    return n;
  }

  std::optional<CanFrame> receive(Nanoseconds timeout) override {
    std::unique_lock lock(bus_->mutex);
    const Clock& clock = bus_->clock;
    const Nanoseconds deadline = clock.now() + timeout;
    while (true) {
      const Nanoseconds now = clock.now();
      if (!self_->queue.empty() && self_->queue.front().deliver_at <= now) {
        CanFrame f = self_->queue.front().frame;
        self_->queue.pop_front();
        f.timestamp = std::max(now, f.timestamp);
        return f;
      }
      if (clock.is_stepped() || now >= deadline) return std::nullopt;
      Nanoseconds wake = deadline;
      if (!self_->queue.empty()) wake = std::min(wake, self_->queue.front().deliver_at);
      bus_->delivered.wait_for(lock, wake - now);
    }
  }

  void set_filters(const std::vector<CanFilter>& filters) override {
    std::lock_guard lock(bus_->mutex);
    self_->filters = filters;
  }
  std::string name() const override { return "virtual:" + self_->name; }
  std::string last_error() const override { return last_error_; }

 private:
  std::shared_ptr<VirtualCanBus::State> bus_;
  std::shared_ptr<Endpoint> self_;
  std::string last_error_;
};

}  // namespace

VirtualCanBus::VirtualCanBus(const Clock& clock, VirtualCanBusOptions options) {
  check_options(options);
  state_ = std::make_shared<State>(clock, options);
}

VirtualCanBus::~VirtualCanBus() = default;

std::unique_ptr<CanChannel> VirtualCanBus::open(const std::string& name) {
  auto ep = std::make_shared<Endpoint>();
  ep->name = name;
  std::lock_guard lock(state_->mutex);
  state_->endpoints.push_back(ep);
  return std::make_unique<VirtualEndpoint>(state_, ep);
}

namespace {
/// Applies `change` to a copy of the bus options and keeps it only if it is valid.
template <typename Change>
void update_options(VirtualCanBus::State& state, Change change) {
  std::lock_guard lock(state.mutex);
  VirtualCanBusOptions o = state.options;
  change(o);
  check_options(o);
  state.options = o;
}
}  // namespace

void VirtualCanBus::set_loss_probability(double p) {
  update_options(*state_, [p](VirtualCanBusOptions& o) { o.loss_probability = p; });
}

void VirtualCanBus::set_delay(Nanoseconds delay) {
  update_options(*state_, [delay](VirtualCanBusOptions& o) { o.delay = delay; });
}

void VirtualCanBus::inject_error(const std::string& endpoint, const CanBusError& error) {
  std::lock_guard lock(state_->mutex);
  for (auto& ep : state_->endpoints) {
    if (ep->name != endpoint) continue;
    CanFrame f = encode_bus_error(error);
    ep->queue.push_back({f, state_->clock.now()});
    state_->delivered.notify_all();
    return;
  }
  throw std::invalid_argument(fmt::format("VirtualCanBus: no endpoint named '{}'", endpoint));
}

std::uint64_t VirtualCanBus::frames_sent() const {
  std::lock_guard lock(state_->mutex);
  return state_->sent;
}

std::uint64_t VirtualCanBus::frames_lost() const {
  std::lock_guard lock(state_->mutex);
  return state_->lost;
}

}  // namespace anguilla::can
