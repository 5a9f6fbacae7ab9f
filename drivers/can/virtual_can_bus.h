#pragma once
/// \file
/// VirtualCanBus: an in-process CAN bus with any number of endpoints. Every frame an endpoint
/// sends is delivered to every *other* endpoint whose filters accept it, in send order, as on
/// a real bus. For fault tests a bus can drop frames (probability per frame, seeded, so runs
/// repeat exactly), delay them, and inject controller error frames into one endpoint.
///
/// Time comes from the Clock given at construction: with a SteppedClock nothing blocks
/// (receive returns what is due at clock.now()); with a SteadyClock receive(timeout) waits
/// on a condition variable, so master and drives may run in separate threads.
///
/// Example:
///   SteppedClock clock;
///   VirtualCanBus bus(clock);
///   auto master = bus.open("master");
///   auto drives = bus.open("drives");
///   master->send(CanFrame::make(0x080, {}));
///   auto sync = drives->receive(Nanoseconds{0});   // the SYNC, timestamped clock.now()

#include <cstdint>
#include <memory>
#include <string>

#include "drivers/can/can_bus_error.h"
#include "drivers/can/can_channel.h"
#include "runtime/clock/clock.h"

namespace anguilla::can {

struct VirtualCanBusOptions {
  double loss_probability = 0.0;  ///< probability in [0, 1] that a sent frame is lost
  Nanoseconds delay{0};           ///< transport delay from send to delivery, >= 0
  std::uint64_t seed = 1;         ///< seeds the loss draws
};

class VirtualCanBus {
 public:
  /// `clock` must outlive the bus and every endpoint. Throws std::invalid_argument for a
  /// loss probability outside [0, 1] or a negative delay.
  explicit VirtualCanBus(const Clock& clock, VirtualCanBusOptions options = {});
  ~VirtualCanBus();

  /// A new endpoint. It may outlive the VirtualCanBus object (the bus state is shared).
  std::unique_ptr<CanChannel> open(const std::string& name);

  void set_loss_probability(double p);
  void set_delay(Nanoseconds delay);
  /// Delivers the error frame for `error` to the endpoint named `endpoint` only, as its own
  /// controller would report it. Throws std::invalid_argument for an unknown name.
  void inject_error(const std::string& endpoint, const CanBusError& error);

  std::uint64_t frames_sent() const;
  std::uint64_t frames_lost() const;

  struct State;

 private:
  std::shared_ptr<State> state_;
};

}  // namespace anguilla::can
