#pragma once
/// \file
/// Pieces every `anguilla` subcommand shares: model options, state parsing, JSON/text output
/// and progress lines for work that takes more than a second.

#include <chrono>
#include <string>

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "runtime/model/eel_parameters.h"

namespace anguilla::app {

/// Adds --links, --drag, --mu-perp, --mu-par to `cmd`, bound to `params`.
void add_model_options(CLI::App* cmd, model::EelParameters* params, std::string* drag);
/// Applies the drag string and validates.
void finish_model_options(model::EelParameters* params, const std::string& drag);

/// Parses a JSON array of numbers given on the command line ("--z0 '[0,0,...]'").
Eigen::VectorXd parse_vector_option(const std::string& text, const std::string& option);

/// Prints one JSON document (pretty) to stdout.
void print_json(const nlohmann::json& j);
/// "[a, b, c]" with `precision` significant digits.
std::string format_vector(const Eigen::VectorXd& v, int precision = 6);

/// Prints progress to stderr, but only once the work has run for more than one second, and
/// then at most every half second (plus `force`d lines).
class Progress {
 public:
  explicit Progress(std::string prefix);
  void operator()(const std::string& line, bool force = false);

 private:
  std::string prefix_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace anguilla::app
