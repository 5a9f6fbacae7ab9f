#include "runtime/gait/gait_file.h"

#include <cmath>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

namespace anguilla::gait {

using nlohmann::json;

json to_json(const Eigen::VectorXd& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

Eigen::VectorXd vector_from_json(const json& j, const std::string& what) {
  if (!j.is_array())
    throw std::invalid_argument(fmt::format("{} must be an array of numbers", what));
  Eigen::VectorXd v(j.size());
  for (size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number())
      throw std::invalid_argument(fmt::format("{}[{}] = {} is not a number", what, i, j[i].dump()));
    v[i] = j[i].get<double>();
    if (!std::isfinite(v[i]))
      throw std::invalid_argument(fmt::format("{}[{}] = {} is not finite", what, i, v[i]));
  }
  return v;
}

namespace {

// Typed, range-checked field readers: every error names the field and the value.
class Fields {
 public:
  /// `owner` names the object in "has no" errors ("gait file", "model"); `key_prefix` is put
  /// before every key in value errors ("" or "model.").
  Fields(const json& j, std::string owner, std::string key_prefix = "")
      : j_(j), owner_(std::move(owner)), prefix_(std::move(key_prefix)) {}

  bool has(const char* key) const { return j_.contains(key); }
  const json& need(const char* key) const {
    if (!j_.contains(key))
      throw std::invalid_argument(fmt::format("{} has no \"{}\"", owner_, key));
    return j_[key];
  }
  int integer(const char* key, int fallback, long min, long max) const {
    if (!j_.contains(key)) return fallback;
    const json& v = j_[key];
    if (!v.is_number_integer())
      throw std::invalid_argument(
          fmt::format("{}{} = {} is not an integer", prefix_, key, v.dump()));
    const long long x = v.get<long long>();
    if (x < min || x > max)
      throw std::invalid_argument(
          fmt::format("{}{} = {} is outside {}..{}", prefix_, key, x, min, max));
    return static_cast<int>(x);
  }
  double number(const char* key, double fallback) const {
    if (!j_.contains(key)) return fallback;
    const json& v = j_[key];
    if (!v.is_number())
      throw std::invalid_argument(fmt::format("{}{} = {} is not a number", prefix_, key, v.dump()));
    return v.get<double>();
  }
  bool boolean(const char* key, bool fallback) const {
    if (!j_.contains(key)) return fallback;
    if (!j_[key].is_boolean())
      throw std::invalid_argument(
          fmt::format("{}{} = {} is not true/false", prefix_, key, j_[key].dump()));
    return j_[key].get<bool>();
  }
  std::string text(const char* key) const {
    if (!j_.contains(key)) return {};
    if (!j_[key].is_string())
      throw std::invalid_argument(
          fmt::format("{}{} = {} is not a string", prefix_, key, j_[key].dump()));
    return j_[key].get<std::string>();
  }
  /// An optional state-sized vector.
  Eigen::VectorXd state(const char* key, int size) const {
    if (!j_.contains(key)) return {};
    Eigen::VectorXd v = vector_from_json(j_[key], key);
    if (v.size() != size)
      throw std::invalid_argument(
          fmt::format("{}{} has {} entries, expected {}", prefix_, key, v.size(), size));
    return v;
  }

 private:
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
  if (!j.is_object()) throw std::invalid_argument("model must be an object");
  const Fields fields(j, "model", "model.");
  model::EelParameters p;
  p.n_links = fields.integer("n_links", p.n_links, 3, model::kMaxLinks);
  p.body_link = fields.integer("body_link", p.body_link, -1, model::kMaxLinks - 1);
  p.half_length = fields.number("half_length", p.half_length);
  p.mass = fields.number("mass", p.mass);
  p.inertia = fields.number("inertia", p.inertia);
  p.mu_perp = fields.number("mu_perp", p.mu_perp);
  p.mu_par = fields.number("mu_par", p.mu_par);
  if (fields.has("drag")) p.drag = model::drag_law_from_string(fields.text("drag"));
  p.validate();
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
            {"steps_per_period", f.steps_per_period},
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
  if (!j.is_object()) throw std::invalid_argument("a gait file is a JSON object");
  const Fields fields(j, "gait file");
  GaitFile f;
  f.params = j.contains("model") ? model_from_json(j["model"]) : model::EelParameters{};
  const int n = f.params.state_dim();
  fields.need("harmonics");
  fields.need("period");
  f.gait.basis = FourierBasis(fields.integer("harmonics", 0, 1, 64), fields.number("period", 0.0));
  f.gait.joints = f.params.shape_dim();
  f.gait.alpha = vector_from_json(fields.need("alpha"), "alpha");
  f.gait.validate();
  fields.need("z0");
  f.z0 = fields.state("z0", n);
  f.z_target = fields.state("z_target", n);
  f.zT = fields.state("zT", n);
  f.weights = fields.state("weights", n);
  f.component_error = fields.state("component_error", n);
  f.periods = fields.integer("periods", 1, 1, 10000);
  f.steps_per_period = fields.integer("steps_per_period", 0, 0, 1'000'000);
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
      throw std::invalid_argument("wave must be an object with alpha and z0");
    f.wave_alpha = vector_from_json(w["alpha"], "wave.alpha");
    f.wave_z0 = vector_from_json(w["z0"], "wave.z0");
    if (f.wave_alpha.size() != f.gait.alpha.size() || f.wave_z0.size() != f.z0.size())
      throw std::invalid_argument("wave.alpha / wave.z0 sizes do not match alpha / z0");
  }
  return f;
}

GaitFile read_gait_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(fmt::format("{}: cannot open the gait file", path));
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(fmt::format("{}: not valid JSON: {}", path, e.what()));
  }
  try {
    return gait_file_from_json(j);
  } catch (const std::exception& e) {
    throw std::invalid_argument(fmt::format("{}: {}", path, e.what()));
  }
}

void write_gait_file(const std::string& path, const GaitFile& file) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write the gait file", path));
  out << to_json(file).dump(2) << "\n";
  if (!out) throw std::runtime_error(fmt::format("{}: write failed", path));
}

}  // namespace anguilla::gait
