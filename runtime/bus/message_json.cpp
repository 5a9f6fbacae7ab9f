#include "runtime/bus/message_json.h"

#include <array>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

namespace anguilla::bus {
using json = nlohmann::ordered_json;

namespace {

json num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

// A value quoted in an error: at most 40 characters of its JSON, so a 60 KB argument is not
// echoed back whole.
std::string brief(const json& v) {
  std::string text = v.dump();
  if (text.size() <= 40) return text;
  return text.substr(0, 40) + "... (" + std::to_string(text.size()) + " characters)";
}

// DDS strings end at the first NUL (the CDR string is NUL-terminated): a string holding one
// would arrive truncated, so it is refused.
std::string checked_string(const json& v, const std::string& path) {
  std::string text = v.get<std::string>();
  const auto nul = text.find('\0');
  if (nul != std::string::npos)
    throw std::invalid_argument(path + ": the string has a NUL character at byte " +
                                std::to_string(nul) +
                                " (a DDS string ends there, so it would arrive truncated)");
  return text;
}

template <typename Range>
json nums(const Range& v) {
  json out = json::array();
  for (double x : v) out.push_back(num(x));
  return out;
}

/// Reads fields of one JSON object, rejecting unknown ones; `path` prefixes error messages.
class Fields {
 public:
  Fields(const json& j, std::string path) : j_(j), path_(std::move(path)) {
    if (!j.is_object())
      throw std::invalid_argument(where() + ": expected a JSON object, got " + brief(j));
  }
  ~Fields() noexcept(false) {
    for (const auto& [key, value] : j_.items()) {
      if (!seen_.contains(key) && std::uncaught_exceptions() == 0) {
        throw std::invalid_argument(where() + ": unknown field '" + key + "'");
      }
    }
  }

  const json* get(const std::string& key) {
    seen_.insert(key);
    auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }
  std::string path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  /// The object in messages: its path, "the sample" at the top.
  std::string where() const { return path_.empty() ? "the sample" : path_; }

  template <typename Setter>
  void real(const std::string& key, Setter set) {
    if (const json* v = get(key)) set(to_double(*v, path(key)));
  }
  template <typename Int>
  static std::string range() {
    return "[" + std::to_string(+std::numeric_limits<Int>::min()) + ", " +
           std::to_string(+std::numeric_limits<Int>::max()) + "]";
  }
  template <typename Int, typename Setter>
  void integer(const std::string& key, Setter set) {
    const json* v = get(key);
    if (!v) return;
    if (!v->is_number_integer())
      throw std::invalid_argument(path(key) + ": expected an integer, got " + brief(*v));
    if (v->is_number_unsigned()) {
      const auto u = v->get<std::uint64_t>();
      if (u > static_cast<std::uint64_t>(std::numeric_limits<Int>::max())) {
        throw std::invalid_argument(path(key) + ": " + brief(*v) + " is out of range " +
                                    range<Int>());
      }
      set(static_cast<Int>(u));
    } else {
      const auto i = v->get<std::int64_t>();
      if (i < static_cast<std::int64_t>(std::numeric_limits<Int>::min()) ||
          (i > 0 && static_cast<std::uint64_t>(i) >
                        static_cast<std::uint64_t>(std::numeric_limits<Int>::max()))) {
        throw std::invalid_argument(path(key) + ": " + brief(*v) + " is out of range " +
                                    range<Int>());
      }
      set(static_cast<Int>(i));
    }
  }
  template <typename Setter>
  void string(const std::string& key, Setter set) {
    const json* v = get(key);
    if (!v) return;
    if (!v->is_string())
      throw std::invalid_argument(path(key) + ": expected a string, got " + brief(*v));
    set(checked_string(*v, path(key)));
  }
  template <typename Setter>
  void reals(const std::string& key, Setter set) {
    const json* v = get(key);
    if (!v) return;
    if (!v->is_array())
      throw std::invalid_argument(path(key) + ": expected an array, got " + brief(*v));
    std::vector<double> out;
    for (std::size_t i = 0; i < v->size(); ++i)
      out.push_back(to_double((*v)[i], path(key) + "[" + std::to_string(i) + "]"));
    set(std::move(out));
  }
  template <std::size_t N>
  void fixed_reals(const std::string& key, std::array<double, N>& out) {
    const json* v = get(key);
    if (!v) return;
    if (!v->is_array() || v->size() != N) {
      throw std::invalid_argument(
          fmt::format("{}: expected an array of {} numbers, got {}", path(key), N,
                      v->is_array() ? fmt::format("{} entries", v->size()) : v->dump()));
    }
    for (std::size_t i = 0; i < N; ++i)
      out[i] = to_double((*v)[i], path(key) + "[" + std::to_string(i) + "]");
  }
  template <typename Reader>
  void object(const std::string& key, Reader read) {
    if (const json* v = get(key)) read(*v, path(key));
  }

  static double to_double(const json& v, const std::string& path) {
    if (v.is_number()) return v.get<double>();
    if (v.is_string()) {
      const auto s = v.get<std::string>();
      if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
      if (s == "inf") return std::numeric_limits<double>::infinity();
      if (s == "-inf") return -std::numeric_limits<double>::infinity();
    }
    throw std::invalid_argument(path + ": expected a number (or \"nan\", \"inf\", \"-inf\"), got " +
                                brief(v));
  }

 private:
  const json& j_;
  std::string path_;
  std::set<std::string> seen_;
};

json header_json(const std_msgs::msg::dds_::Header_& h) {
  return {{"stamp", {{"sec", h.stamp().sec()}, {"nanosec", h.stamp().nanosec()}}},
          {"frame_id", h.frame_id()}};
}

void read_header(const json& j, const std::string& path, std_msgs::msg::dds_::Header_& h) {
  Fields f(j, path);
  f.object("stamp", [&](const json& s, const std::string& p) {
    Fields t(s, p);
    t.integer<std::int32_t>("sec", [&](std::int32_t v) { h.stamp().sec(v); });
    t.integer<std::uint32_t>("nanosec", [&](std::uint32_t v) { h.stamp().nanosec(v); });
  });
  f.string("frame_id", [&](std::string v) { h.frame_id(std::move(v)); });
}

template <typename Vec3>
json vec3_json(const Vec3& v) {
  return {{"x", num(v.x())}, {"y", num(v.y())}, {"z", num(v.z())}};
}

template <typename Vec3>
void read_vec3(const json& j, const std::string& path, Vec3& v) {
  Fields f(j, path);
  f.real("x", [&](double x) { v.x(x); });
  f.real("y", [&](double x) { v.y(x); });
  f.real("z", [&](double x) { v.z(x); });
}

json quaternion_json(const geometry_msgs::msg::dds_::Quaternion_& q) {
  return {{"x", num(q.x())}, {"y", num(q.y())}, {"z", num(q.z())}, {"w", num(q.w())}};
}

void read_quaternion(const json& j, const std::string& path,
                     geometry_msgs::msg::dds_::Quaternion_& q) {
  Fields f(j, path);
  f.real("x", [&](double x) { q.x(x); });
  f.real("y", [&](double x) { q.y(x); });
  f.real("z", [&](double x) { q.z(x); });
  f.real("w", [&](double x) { q.w(x); });
}

json pose_json(const geometry_msgs::msg::dds_::Pose_& p) {
  return {{"position", vec3_json(p.position())}, {"orientation", quaternion_json(p.orientation())}};
}

void read_pose(const json& j, const std::string& path, geometry_msgs::msg::dds_::Pose_& p) {
  Fields f(j, path);
  f.object("position", [&](const json& v, const std::string& q) { read_vec3(v, q, p.position()); });
  f.object("orientation",
           [&](const json& v, const std::string& q) { read_quaternion(v, q, p.orientation()); });
}

json twist_json(const geometry_msgs::msg::dds_::Twist_& t) {
  return {{"linear", vec3_json(t.linear())}, {"angular", vec3_json(t.angular())}};
}

void read_twist(const json& j, const std::string& path, geometry_msgs::msg::dds_::Twist_& t) {
  Fields f(j, path);
  f.object("linear", [&](const json& v, const std::string& p) { read_vec3(v, p, t.linear()); });
  f.object("angular", [&](const json& v, const std::string& p) { read_vec3(v, p, t.angular()); });
}

json transform_stamped_json(const geometry_msgs::msg::dds_::TransformStamped_& t) {
  return {{"header", header_json(t.header())},
          {"child_frame_id", t.child_frame_id()},
          {"transform",
           {{"translation", vec3_json(t.transform().translation())},
            {"rotation", quaternion_json(t.transform().rotation())}}}};
}

void read_transform_stamped(const json& j, const std::string& path,
                            geometry_msgs::msg::dds_::TransformStamped_& t) {
  Fields f(j, path);
  f.object("header", [&](const json& h, const std::string& p) { read_header(h, p, t.header()); });
  f.string("child_frame_id", [&](std::string v) { t.child_frame_id(std::move(v)); });
  f.object("transform", [&](const json& v, const std::string& p) {
    Fields g(v, p);
    g.object("translation", [&](const json& w, const std::string& q) {
      read_vec3(w, q, t.transform().translation());
    });
    g.object("rotation", [&](const json& w, const std::string& q) {
      read_quaternion(w, q, t.transform().rotation());
    });
  });
}

}  // namespace

json to_json(const geometry_msgs::msg::dds_::PoseStamped_& m) {
  return {{"header", header_json(m.header())}, {"pose", pose_json(m.pose())}};
}

json to_json(const geometry_msgs::msg::dds_::Twist_& m) { return twist_json(m); }

json to_json(const sensor_msgs::msg::dds_::JointState_& m) {
  return {{"header", header_json(m.header())},
          {"name", m.name()},
          {"position", nums(m.position())},
          {"velocity", nums(m.velocity())},
          {"effort", nums(m.effort())}};
}

json to_json(const nav_msgs::msg::dds_::Odometry_& m) {
  return {
      {"header", header_json(m.header())},
      {"child_frame_id", m.child_frame_id()},
      {"pose", {{"pose", pose_json(m.pose().pose())}, {"covariance", nums(m.pose().covariance())}}},
      {"twist",
       {{"twist", twist_json(m.twist().twist())}, {"covariance", nums(m.twist().covariance())}}}};
}

json to_json(const tf2_msgs::msg::dds_::TFMessage_& m) {
  json transforms = json::array();
  for (const auto& t : m.transforms()) transforms.push_back(transform_stamped_json(t));
  return {{"transforms", transforms}};
}

json to_json(const anguilla_msgs::msg::dds_::BodyState_& m) {
  return {{"header", header_json(m.header())},
          {"sequence_number", m.sequence_number()},
          {"x", num(m.x())},
          {"y", num(m.y())},
          {"theta", num(m.theta())},
          {"px", num(m.px())},
          {"py", num(m.py())},
          {"ptheta", num(m.ptheta())},
          {"shape", nums(m.shape())},
          {"shape_velocity", nums(m.shape_velocity())},
          {"covariance", nums(m.covariance())}};
}

json to_json(const anguilla_msgs::msg::dds_::MissionStatus_& m) {
  return {
      {"header", header_json(m.header())}, {"mission", m.mission()},        {"step", m.step()},
      {"primitive", m.primitive()},        {"progress", num(m.progress())}, {"state", m.state()},
      {"last_error", m.last_error()}};
}

json to_json(const anguilla_msgs::msg::dds_::MissionCommand_& m) {
  return {{"header", header_json(m.header())}, {"command", m.command()}, {"reason", m.reason()}};
}

json to_json(const anguilla_msgs::msg::dds_::SafetyStatus_& m) {
  return {{"header", header_json(m.header())}, {"state", m.state()}, {"reasons", m.reasons()},
          {"since", num(m.since())},           {"stops", m.stops()}, {"recoveries", m.recoveries()},
          {"recovering", m.recovering()}};
}

void from_json(const json& j, geometry_msgs::msg::dds_::PoseStamped_& m) {
  Fields f(j, "");
  f.object("header", [&](const json& h, const std::string& p) { read_header(h, p, m.header()); });
  f.object("pose", [&](const json& v, const std::string& p) { read_pose(v, p, m.pose()); });
}

void from_json(const json& j, geometry_msgs::msg::dds_::Twist_& m) { read_twist(j, "", m); }

void from_json(const json& j, sensor_msgs::msg::dds_::JointState_& m) {
  Fields f(j, "");
  f.object("header", [&](const json& h, const std::string& p) { read_header(h, p, m.header()); });
  f.object("name", [&](const json& v, const std::string& p) {
    if (!v.is_array()) throw std::invalid_argument(p + ": expected an array of strings");
    std::vector<std::string> names;
    for (const json& n : v) {
      if (!n.is_string()) throw std::invalid_argument(p + ": expected strings, got " + brief(n));
      names.push_back(checked_string(n, p + "[" + std::to_string(names.size()) + "]"));
    }
    m.name(std::move(names));
  });
  f.reals("position", [&](std::vector<double> v) { m.position(std::move(v)); });
  f.reals("velocity", [&](std::vector<double> v) { m.velocity(std::move(v)); });
  f.reals("effort", [&](std::vector<double> v) { m.effort(std::move(v)); });
}

void from_json(const json& j, nav_msgs::msg::dds_::Odometry_& m) {
  Fields f(j, "");
  f.object("header", [&](const json& h, const std::string& p) { read_header(h, p, m.header()); });
  f.string("child_frame_id", [&](std::string v) { m.child_frame_id(std::move(v)); });
  f.object("pose", [&](const json& v, const std::string& p) {
    Fields g(v, p);
    g.object("pose",
             [&](const json& w, const std::string& q) { read_pose(w, q, m.pose().pose()); });
    g.fixed_reals("covariance", m.pose().covariance());
  });
  f.object("twist", [&](const json& v, const std::string& p) {
    Fields g(v, p);
    g.object("twist",
             [&](const json& w, const std::string& q) { read_twist(w, q, m.twist().twist()); });
    g.fixed_reals("covariance", m.twist().covariance());
  });
}

void from_json(const json& j, tf2_msgs::msg::dds_::TFMessage_& m) {
  Fields f(j, "");
  f.object("transforms", [&](const json& v, const std::string& p) {
    if (!v.is_array()) throw std::invalid_argument(p + ": expected an array, got " + v.dump());
    std::vector<geometry_msgs::msg::dds_::TransformStamped_> transforms(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      read_transform_stamped(v[i], p + "[" + std::to_string(i) + "]", transforms[i]);
    }
    m.transforms(std::move(transforms));
  });
}

void from_json(const json& j, anguilla_msgs::msg::dds_::BodyState_& m) {
  Fields f(j, "");
  f.object("header", [&](const json& h, const std::string& p) { read_header(h, p, m.header()); });
  f.integer<std::uint64_t>("sequence_number", [&](std::uint64_t v) { m.sequence_number(v); });
  f.real("x", [&](double v) { m.x(v); });
  f.real("y", [&](double v) { m.y(v); });
  f.real("theta", [&](double v) { m.theta(v); });
  f.real("px", [&](double v) { m.px(v); });
  f.real("py", [&](double v) { m.py(v); });
  f.real("ptheta", [&](double v) { m.ptheta(v); });
  f.reals("shape", [&](std::vector<double> v) { m.shape(std::move(v)); });
  f.reals("shape_velocity", [&](std::vector<double> v) { m.shape_velocity(std::move(v)); });
  f.reals("covariance", [&](std::vector<double> v) { m.covariance(std::move(v)); });
}

void from_json(const json& j, anguilla_msgs::msg::dds_::MissionStatus_& m) {
  Fields f(j, "");
  f.object("header", [&](const json& h, const std::string& p) { read_header(h, p, m.header()); });
  f.string("mission", [&](std::string v) { m.mission(std::move(v)); });
  f.integer<std::uint32_t>("step", [&](std::uint32_t v) { m.step(v); });
  f.string("primitive", [&](std::string v) { m.primitive(std::move(v)); });
  f.real("progress", [&](double v) { m.progress(v); });
  f.integer<std::uint8_t>("state", [&](std::uint8_t v) { m.state(v); });
  f.string("last_error", [&](std::string v) { m.last_error(std::move(v)); });
}

void from_json(const json& j, anguilla_msgs::msg::dds_::MissionCommand_& m) {
  Fields f(j, "");
  f.object("header", [&](const json& h, const std::string& p) { read_header(h, p, m.header()); });
  f.integer<std::uint8_t>("command", [&](std::uint8_t v) { m.command(v); });
  f.string("reason", [&](std::string v) { m.reason(std::move(v)); });
}

void from_json(const json& j, anguilla_msgs::msg::dds_::SafetyStatus_& m) {
  Fields f(j, "");
  f.object("header", [&](const json& h, const std::string& p) { read_header(h, p, m.header()); });
  f.integer<std::uint8_t>("state", [&](std::uint8_t v) { m.state(v); });
  f.object("reasons", [&](const json& v, const std::string& p) {
    if (!v.is_array()) throw std::invalid_argument(p + ": expected an array of strings");
    std::vector<std::string> reasons;
    for (const json& n : v) {
      if (!n.is_string()) throw std::invalid_argument(p + ": expected strings, got " + brief(n));
      reasons.push_back(checked_string(n, p + "[" + std::to_string(reasons.size()) + "]"));
    }
    m.reasons(std::move(reasons));
  });
  f.real("since", [&](double v) { m.since(v); });
  f.integer<std::uint32_t>("stops", [&](std::uint32_t v) { m.stops(v); });
  f.integer<std::uint32_t>("recoveries", [&](std::uint32_t v) { m.recoveries(v); });
  f.object("recovering", [&](const json& v, const std::string& p) {
    if (!v.is_boolean())
      throw std::invalid_argument(p + ": expected true or false, got " + brief(v));
    m.recovering(v.get<bool>());
  });
}

namespace {
void flatten(const json& j, const std::string& path, std::string& out) {
  const auto has_objects = [](const json& a) {
    for (const json& e : a)
      if (e.is_object()) return true;
    return false;
  };
  if (j.is_object()) {
    for (const auto& [key, value] : j.items())
      flatten(value, path.empty() ? key : path + "." + key, out);
  } else if (j.is_array() && has_objects(j)) {
    for (std::size_t i = 0; i < j.size(); ++i)
      flatten(j[i], path + "[" + std::to_string(i) + "]", out);
  } else {
    out += path + ": " + j.dump() + "\n";
  }
}
}  // namespace

std::string to_text(const json& j) {
  std::string out;
  flatten(j, "", out);
  return out;
}

}  // namespace anguilla::bus
