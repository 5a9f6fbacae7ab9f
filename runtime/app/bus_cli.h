#pragma once
/// \file
/// What the bus subcommands (echo, topics, publish) share: the participant options on the
/// command line and waiting that Ctrl-C interrupts.
///   --domain N       DDS domain id (default $ANGUILLA_DDS_DOMAIN, else $ROS_DOMAIN_ID, else 0)
///   --dds-network    open the participant to other hosts (default: this machine only)
///   --dds-profile F  Fast DDS XML file defining anguilla_localhost / anguilla_network

#include <chrono>
#include <functional>

#include <CLI/CLI.hpp>

#include "runtime/bus/participant.h"

namespace anguilla::app {

/// Longest wait a bus tool accepts (--timeout, --linger) [s]: 1e6 s, 11.6 days; the
/// deadlines (steady_clock ns, Fast DDS's int32 seconds) hold it without overflow.
inline constexpr double kMaxWaitSeconds = 1e6;

void add_participant_options(CLI::App* command, bus::ParticipantOptions& options);

/// Waits until `done()` is true, `timeout` has passed (zero: no timeout) or SIGINT/SIGTERM
/// arrives; polls every 10 ms. Returns true if done() became true.
bool wait_for(const std::function<bool()>& done, std::chrono::duration<double> timeout);

}  // namespace anguilla::app
