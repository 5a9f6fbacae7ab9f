#include "runtime/app/cli_common.h"

#include <cstdio>
#include <iostream>
#include <stdexcept>

#include <fmt/format.h>

#include "runtime/gait/gait_file.h"

namespace anguilla::app {

void add_model_options(CLI::App* cmd, model::EelParameters* params, std::string* drag) {
  cmd->add_option("--links", params->n_links, "Number of links (>= 3)")->capture_default_str();
  cmd->add_option("--drag", *drag, "Drag law: linear (planning model) or quadratic (paper eq. 1)")
      ->capture_default_str();
  cmd->add_option("--mu-perp", params->mu_perp, "Perpendicular drag coefficient")
      ->capture_default_str();
  cmd->add_option("--mu-par", params->mu_par, "Parallel drag coefficient")->capture_default_str();
}

void finish_model_options(model::EelParameters* params, const std::string& drag) {
  params->drag = model::drag_law_from_string(drag);
  params->validate();
}

Eigen::VectorXd parse_vector_option(const std::string& text, const std::string& option) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(
        fmt::format("{} '{}' is not a JSON array of numbers: {}", option, text, e.what()));
  }
  return gait::vector_from_json(j, option);
}

void print_json(const nlohmann::json& j) { std::cout << j.dump(2) << std::endl; }

std::string format_vector(const Eigen::VectorXd& v, int precision) {
  std::string out = "[";
  for (int i = 0; i < v.size(); ++i)
    out += fmt::format("{}{:.{}g}", i ? ", " : "", v[i], precision);
  return out + "]";
}

Progress::Progress(std::string prefix)
    : prefix_(std::move(prefix)), start_(std::chrono::steady_clock::now()), last_(start_) {}

void Progress::operator()(const std::string& line, bool force) {
  using namespace std::chrono;
  const auto now = steady_clock::now();
  const double elapsed = duration<double>(now - start_).count();
  if (!force && (elapsed < 1.0 || duration<double>(now - last_).count() < 0.5)) return;
  last_ = now;
  std::fprintf(stderr, "%s [%6.1f s] %s\n", prefix_.c_str(), elapsed, line.c_str());
}

}  // namespace anguilla::app
