#include "runtime/gait/gait_file.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "runtime/gait/gait_ranges.h"
#include "runtime/model/field_error.h"
#include "runtime/model/replace_file.h"

namespace anguilla::gait {

using nlohmann::json;

json to_json(const Eigen::VectorXd& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

std::string json_error_text(const json::exception& e) {
  // "[json.exception.parse_error.101] parse error at line 1, column 5: ...": the bracketed id
  // says nothing to a user; the message itself may quote a long token, so it is capped.
  std::string_view what = e.what();
  if (what.starts_with("[json.exception.")) {
    const auto close = what.find("] ");
    if (close != std::string_view::npos) what.remove_prefix(close + 2);
  }
  return model::abbreviate(what, 200);
}

std::string brief(const json& value) { return model::abbreviate(value.dump(), 40); }

namespace {
// Every field a gait file may hold (docs/cli.md "Gait file"): another one is a typo that would be
// ignored silently ("peroids": 3 plays one period), so it is refused.
void reject_unknown_fields(const json& j, std::initializer_list<std::string_view> known,
                           std::string_view prefix) {
  for (const auto& [key, value] : j.items())
    if (std::find(known.begin(), known.end(), key) == known.end())
      throw model::FieldError(
          std::string(prefix) + key,
          fmt::format("unknown field `{}{}` (a typo? the README's gait file table lists them)",
                      prefix, model::abbreviate(key)));
}
}  // namespace

Eigen::VectorXd vector_from_json(const json& j, const std::string& what) {
  if (!j.is_array())
    throw model::FieldError(what,
                            fmt::format("`{}` = {} is not an array of numbers", what, brief(j)));
  Eigen::VectorXd v(j.size());
  for (size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number())
      throw model::FieldError(what,
                              fmt::format("`{}`[{}] = {} is not a number", what, i, brief(j[i])));
    v[i] = j[i].get<double>();
    if (!std::isfinite(v[i]))
      throw model::FieldError(what, fmt::format("`{}`[{}] = {} is not finite", what, i, v[i]));
  }
  return v;
}

namespace {

using model::FieldError;

// Typed, range-checked field readers: every error names the field (`key`, or `model.key` in
// the model object) and the value.
class Fields {
 public:
  /// `owner` names the object in "has no" errors ("gait file", "model"); `key_prefix` is put
  /// before every key ("" or "model.").
  Fields(const json& j, std::string owner, std::string key_prefix = "")
      : j_(j), owner_(std::move(owner)), prefix_(std::move(key_prefix)) {}

  bool has(const char* key) const { return j_.contains(key); }
  const json& need(const char* key) const {
    if (!j_.contains(key))
      throw FieldError(name(key), fmt::format("{} has no `{}`", owner_, name(key)));
    return j_[key];
  }
  int integer(const char* key, int fallback, long min, long max) const {
    if (!j_.contains(key)) return fallback;
    const json& v = j_[key];
    if (!v.is_number_integer())
      throw FieldError(name(key), fmt::format("`{}` = {} is not an integer", name(key), brief(v)));
    if (v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long>(max))
      model::check_range(name(key), static_cast<double>(v.get<unsigned long long>()),
                         static_cast<double>(min), static_cast<double>(max));
    const long long x = v.get<long long>();
    model::check_range<long long>(name(key), x, min, max);
    return static_cast<int>(x);
  }
  double number(const char* key, double fallback) const {
    if (!j_.contains(key)) return fallback;
    const json& v = j_[key];
    if (!v.is_number())
      throw FieldError(name(key), fmt::format("`{}` = {} is not a number", name(key), brief(v)));
    return v.get<double>();
  }
  bool boolean(const char* key, bool fallback) const {
    if (!j_.contains(key)) return fallback;
    if (!j_[key].is_boolean())
      throw FieldError(name(key),
                       fmt::format("`{}` = {} is not true/false", name(key), brief(j_[key])));
    return j_[key].get<bool>();
  }
  std::string text(const char* key) const {
    if (!j_.contains(key)) return {};
    if (!j_[key].is_string())
      throw FieldError(name(key),
                       fmt::format("`{}` = {} is not a string", name(key), brief(j_[key])));
    return j_[key].get<std::string>();
  }
  /// An optional state-sized vector.
  Eigen::VectorXd state(const char* key, int size) const {
    if (!j_.contains(key)) return {};
    Eigen::VectorXd v = vector_from_json(j_[key], name(key));
    if (v.size() != size)
      throw FieldError(name(key),
                       fmt::format("`{}` has {} entries, expected {}", name(key), v.size(), size));
    return v;
  }

 private:
  std::string name(const char* key) const { return prefix_ + key; }

  const json& j_;
  std::string owner_, prefix_;
};

}  // namespace

json model_to_json(const model::EelParameters& p) {
  return {{"n_links", p.n_links},         {"body_link", p.body()},
          {"half_length", p.half_length}, {"mass", p.mass},
          {"inertia", p.inertia},         {"mu_perp", p.mu_perp},
          {"mu_par", p.mu_par},           {"drag", model::to_string(p.drag)}};
}

model::EelParameters model_from_json(const json& j) {
  if (!j.is_object())
    throw FieldError("model", fmt::format("`model` = {} is not an object", brief(j)));
  const Fields fields(j, "model", "model.");
  reject_unknown_fields(
      j, {"n_links", "body_link", "half_length", "mass", "inertia", "mu_perp", "mu_par", "drag"},
      "model.");
  model::EelParameters p;
  p.n_links = fields.integer("n_links", p.n_links, 3, model::kMaxLinks);
  p.body_link = fields.integer("body_link", p.body_link, -1, model::kMaxLinks - 1);
  p.half_length = fields.number("half_length", p.half_length);
  p.mass = fields.number("mass", p.mass);
  p.inertia = fields.number("inertia", p.inertia);
  p.mu_perp = fields.number("mu_perp", p.mu_perp);
  p.mu_par = fields.number("mu_par", p.mu_par);
  try {
    if (fields.has("drag")) p.drag = model::drag_law_from_string(fields.text("drag"));
    p.validate();
  } catch (const FieldError& e) {  // the model's own field names, as the file spells them
    throw FieldError("model." + e.field(), e.render({{e.field(), "model." + e.field()}}));
  }
  return p;
}

json to_json(const GaitFile& f) {
  json j = {{"alpha", to_json(f.gait.alpha)},
            {"harmonics", f.gait.basis.harmonics()},
            {"period", f.gait.basis.period()},
            {"z0", to_json(f.z0)},
            {"z_target", to_json(f.z_target)},
            {"zT", to_json(f.zT)},
            {"j", f.j},
            {"terminal_error", f.terminal_error},
            {"success", f.success},
            {"message", f.message},
            {"periods", f.periods},
            {"steps_per_period", f.steps_per_period > 0 ? f.steps_per_period
                                                        : default_steps_per_period(
                                                              f.gait.basis.period(), f.integrator)},
            {"integrator", model::to_string(f.integrator)},
            {"weights", to_json(f.weights)},
            {"component_error", to_json(f.component_error)},
            {"iterations", f.iterations},
            {"solve_time_s", f.solve_time_s},
            {"gamma", f.gamma},
            {"j_wave", f.j_wave},
            {"model", model_to_json(f.params)}};
  if (!f.primitive.empty()) j["primitive"] = f.primitive;
  if (f.wave_alpha.size() > 0)
    j["wave"] = {{"alpha", to_json(f.wave_alpha)}, {"z0", to_json(f.wave_z0)}};
  return j;
}

GaitFile gait_file_from_json(const json& j) {
  if (!j.is_object())
    throw FieldError("gait file", fmt::format("a gait file is a JSON object, not {}", brief(j)));
  const Fields fields(j, "the gait file");
  reject_unknown_fields(j, {"alpha",      "harmonics",
                            "period",     "z0",
                            "z_target",   "zT",
                            "j",          "terminal_error",
                            "success",    "message",
                            "periods",    "steps_per_period",
                            "weights",    "component_error",
                            "iterations", "solve_time_s",
                            "gamma",      "j_wave",
                            "model",      "primitive",
                            "wave",       "cache_key",
                            "integrator"},  // cache_key: gait_cache.h's entries
                        "");
  GaitFile f;
  f.params = j.contains("model") ? model_from_json(j["model"]) : model::EelParameters{};
  const int n = f.params.state_dim();
  fields.need("harmonics");
  fields.need("period");
  f.gait.basis = FourierBasis(fields.integer("harmonics", 0, kMinHarmonics, kMaxHarmonics),
                              fields.number("period", 0.0));
  f.gait.joints = f.params.shape_dim();
  f.gait.alpha = vector_from_json(fields.need("alpha"), "alpha");
  f.gait.validate();
  fields.need("z0");
  f.z0 = fields.state("z0", n);
  check_state("z0", f.z0, f.params);
  f.z_target = fields.state("z_target", n);
  f.zT = fields.state("zT", n);
  f.weights = fields.state("weights", n);
  for (int i = 0; i < f.weights.size(); ++i)
    model::check_range("weights", f.weights[i], 0.0, kMaxWeight, fmt::format("`weights`[{}]", i));
  f.component_error = fields.state("component_error", n);
  f.periods = fields.integer("periods", 1, kMinPeriods, kMaxPeriods);
  const std::string integrator = fields.text("integrator");
  f.integrator =
      integrator.empty() ? kDefaultIntegrator : model::integrator_from_string(integrator);
  f.steps_per_period = fields.integer("steps_per_period",
                                      default_steps_per_period(f.gait.basis.period(), f.integrator),
                                      kMinStepsPerPeriod, kMaxStepsPerPeriod);
  check_integration(f.gait.basis.period(), f.periods, f.steps_per_period, f.integrator);
  f.primitive = fields.text("primitive");
  f.j = fields.number("j", f.gait.cost());
  f.terminal_error = fields.number("terminal_error", 0.0);
  f.success = fields.boolean("success", true);
  f.message = fields.text("message");
  f.iterations = fields.integer("iterations", 0, 0, 1'000'000'000);
  f.solve_time_s = fields.number("solve_time_s", 0.0);
  f.gamma = fields.number("gamma", 0.0);
  f.j_wave = fields.number("j_wave", 0.0);
  if (j.contains("wave")) {
    const json& w = j["wave"];
    if (!w.is_object() || !w.contains("alpha") || !w.contains("z0"))
      throw FieldError("wave",
                       fmt::format("`wave` = {} is not an object with alpha and z0", brief(w)));
    f.wave_alpha = vector_from_json(w["alpha"], "wave.alpha");
    f.wave_z0 = vector_from_json(w["z0"], "wave.z0");
    if (f.wave_alpha.size() != f.gait.alpha.size())
      throw FieldError("wave.alpha", fmt::format("`wave.alpha` has {} entries, `alpha` {}",
                                                 f.wave_alpha.size(), f.gait.alpha.size()));
    check_alpha(f.wave_alpha, "wave.alpha");
    check_state("wave.z0", f.wave_z0, f.params);
  }
  return f;
}

GaitFile read_gait_file(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw std::invalid_argument(
        fmt::format("{}: cannot open the gait file: {}", path, std::strerror(errno)));
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {  // parse_error, or out_of_range: a number beyond a double
    throw std::invalid_argument(fmt::format("{}: not valid JSON: {}", path, json_error_text(e)));
  }
  try {
    return gait_file_from_json(j);
  } catch (const FieldError& e) {
    throw e.prefixed(path + ": ");
  } catch (const std::exception& e) {
    throw std::invalid_argument(fmt::format("{}: {}", path, e.what()));
  }
}

void write_gait_file(const std::string& path, const GaitFile& file) {
  const json j = to_json(file);
  try {
    gait_file_from_json(j);  // what is written must read back: the same checks as simulate's
  } catch (const std::exception& e) {
    throw std::runtime_error(
        fmt::format("{}: not written, the gait would not read back: {}", path, e.what()));
  }
  const std::string text = j.dump(2) + "\n";
  model::replace_file(path, text);  // a failed write leaves an earlier file as it was
}

}  // namespace anguilla::gait
