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

void add_participant_options(CLI::App* command, bus::ParticipantOptions& options);

/// Waits until `done()` is true, `timeout` has passed (zero: no timeout) or SIGINT/SIGTERM
/// arrives; polls every 10 ms. Returns true if done() became true.
bool wait_for(const std::function<bool()>& done, std::chrono::duration<double> timeout);

}  // namespace anguilla::app
