#include "runtime/app/cli_common.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

#include <fmt/format.h>

#include "drivers/sim/fault_injection.h"
#include "runtime/gait/gait_file.h"
#include "runtime/model/number_text.h"

namespace anguilla::app {

namespace {

// The text as typed, quoted when it is not a plain token, at most 60 characters.
std::string as_typed(std::string_view text) {
  const std::string shown = model::abbreviate(text);
  const bool plain = !text.empty() && text.find_first_of(" \t\n'\"") == std::string_view::npos &&
                     text.size() <= 60;
  return plain ? shown : "'" + shown + "'";
}

// "--steps -1", or "ROS_DOMAIN_ID=999" for a variable (an option name ending in '=').
std::string named(std::string_view option, std::string_view text) {
  return fmt::format("{}{}{}", option, option.ends_with('=') ? "" : " ", as_typed(text));
}

[[noreturn]] void out_of_range(std::string_view option, std::string_view text, double lo,
                               double hi) {
  throw std::invalid_argument(fmt::format("{} is out of range [{}, {}]", named(option, text),
                                          model::compact(lo), model::compact(hi)));
}

// "--count" for "--count,-n": how an option is named in messages.
std::string display_name(const std::string& names) {
  std::string best;
  std::size_t start = 0;
  while (start <= names.size()) {
    const std::size_t end = std::min(names.find(',', start), names.size());
    const std::string name = names.substr(start, end - start);
    if (name.size() > best.size()) best = name;
    start = end + 1;
  }
  return best;
}

std::string range_help(const std::string& help, double lo, double hi) {
  return fmt::format("{} [{}, {}]", help, model::compact(lo), model::compact(hi));
}

}  // namespace

double parse_real(std::string_view option, std::string_view text, double lo, double hi) {
  double value = 0.0;
  const model::NumberText r = model::parse_decimal(text, &value);
  if (r == model::NumberText::kTooSmall)
    throw std::invalid_argument(fmt::format("{} {}", named(option, text), model::kTooSmallText));
  if (r == model::NumberText::kOutOfRange) out_of_range(option, text, lo, hi);
  if (r != model::NumberText::kOk)
    throw std::invalid_argument(fmt::format("{} is not a number", named(option, text)));
  if (!std::isfinite(value))
    throw std::invalid_argument(fmt::format("{} is not a finite number", named(option, text)));
  if (value < lo || value > hi) out_of_range(option, text, lo, hi);
  return value;
}

std::int64_t parse_integer(std::string_view option, std::string_view text, std::int64_t lo,
                           std::int64_t hi) {
  std::int64_t value = 0;
  const model::NumberText r = model::parse_decimal(text, &value);
  if (r == model::NumberText::kOutOfRange)
    out_of_range(option, text, static_cast<double>(lo), static_cast<double>(hi));
  if (r != model::NumberText::kOk)
    throw std::invalid_argument(fmt::format("{} is not an integer", named(option, text)));
  if (value < lo || value > hi)
    out_of_range(option, text, static_cast<double>(lo), static_cast<double>(hi));
  return value;
}

std::vector<int> parse_integer_list(std::string_view option, std::string_view text, int lo,
                                    int hi) {
  std::vector<int> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string entry =
        fmt::format("{} {}: entry {}", option, as_typed(text), values.size() + 1);
    values.push_back(
        static_cast<int>(parse_integer(entry, text.substr(start, comma - start), lo, hi)));
    if (comma == text.size()) return values;
    start = comma + 1;
  }
}

std::uint64_t parse_unsigned(std::string_view option, std::string_view text) {
  std::uint64_t value = 0;
  const model::NumberText r = model::parse_decimal(text, &value);
  if (r == model::NumberText::kOutOfRange)
    out_of_range(option, text, 0.0, static_cast<double>(std::numeric_limits<std::uint64_t>::max()));
  if (r != model::NumberText::kOk)
    throw std::invalid_argument(
        fmt::format("{} is not a non-negative integer", named(option, text)));
  return value;
}

namespace {
// An option whose text goes through parse(option name, text) into *target, with its range in
// the help: the one shape of every numeric option.
template <typename T, typename Parse>
CLI::Option* add_parsed_option(CLI::App* cmd, const std::string& name, T* target, Parse parse,
                               double lo, double hi, const std::string& help, const char* type) {
  return cmd
      ->add_option_function<std::string>(
          name,
          [name = display_name(name), target, parse](const std::string& text) {
            *target = parse(name, text);
          },
          range_help(help, lo, hi))
      ->type_name(type);
}
}  // namespace

CLI::Option* add_real_option(CLI::App* cmd, const std::string& name, double* target, double lo,
                             double hi, const std::string& help) {
  const auto parse = [lo, hi](const std::string& n, const std::string& t) {
    return parse_real(n, t, lo, hi);
  };
  return add_parsed_option(cmd, name, target, parse, lo, hi, help, "FLOAT")
      ->default_str(model::compact(*target));
}

CLI::Option* add_real_option(CLI::App* cmd, const std::string& name, std::optional<double>* target,
                             double lo, double hi, const std::string& help) {
  const auto parse = [lo, hi](const std::string& n, const std::string& t) {
    return parse_real(n, t, lo, hi);
  };
  return add_parsed_option(cmd, name, target, parse, lo, hi, help, "FLOAT");
}

CLI::Option* add_integer_option(CLI::App* cmd, const std::string& name, int* target, int lo, int hi,
                                const std::string& help) {
  const auto parse = [lo, hi](const std::string& n, const std::string& t) {
    return static_cast<int>(parse_integer(n, t, lo, hi));
  };
  return add_parsed_option(cmd, name, target, parse, lo, hi, help, "INT")
      ->default_str(std::to_string(*target));
}

CLI::Option* add_integer_list_option(CLI::App* cmd, const std::string& name,
                                     std::vector<int>* target, int lo, int hi,
                                     const std::string& help) {
  const auto parse = [lo, hi](const std::string& n, const std::string& t) {
    return parse_integer_list(n, t, lo, hi);
  };
  return add_parsed_option(cmd, name, target, parse, lo, hi, help, "INT,...")
      ->default_str(fmt::format("{}", fmt::join(*target, ",")));
}

CLI::Option* add_unsigned_option(CLI::App* cmd, const std::string& name, std::uint64_t* target,
                                 const std::string& help) {
  return cmd
      ->add_option_function<std::string>(
          name,
          [name = display_name(name), target](const std::string& text) {
            *target = parse_unsigned(name, text);
          },
          help)
      ->type_name("UINT")
      ->default_str(std::to_string(*target));
}

CLI::Option* add_choice_option(CLI::App* cmd, const std::string& name, std::string* target,
                               std::vector<std::string> choices, const std::string& help) {
  const std::string list = fmt::format("{}", fmt::join(choices, ", "));
  return cmd
      ->add_option_function<std::string>(
          name,
          [name = display_name(name), target, choices, list](const std::string& text) {
            if (std::find(choices.begin(), choices.end(), text) == choices.end())
              throw std::invalid_argument(
                  fmt::format("{} {} is not one of: {}", name, as_typed(text), list));
            *target = text;
          },
          fmt::format("{} ({})", help, fmt::join(choices, " | ")))
      ->default_str(*target);
}

FaultSpec parse_fault_spec(const std::string& spec, std::string_view target_name, int lo, int hi,
                           double max_seconds) {
  const std::string shown = "--fault '" + model::abbreviate(spec) + "'";
  const auto colon = spec.find(':');
  const auto at = spec.find('@');
  if (colon == std::string::npos || at == std::string::npos || at < colon)
    throw std::invalid_argument(
        fmt::format("{}: expected KIND:{}@SECONDS", shown, fmt::format("{}", target_name)));
  FaultSpec f;
  f.kind = spec.substr(0, colon);
  const auto kinds = sim::fault_kinds();
  if (std::find(kinds.begin(), kinds.end(), f.kind) == kinds.end())
    throw std::invalid_argument(fmt::format("{}: unknown kind '{}' (one of: {})", shown,
                                            model::abbreviate(f.kind), sim::fault_kind_list()));
  f.target = static_cast<int>(parse_integer(fmt::format("{}: {}", shown, target_name),
                                            spec.substr(colon + 1, at - colon - 1), lo, hi));
  f.seconds = parse_real(shown + ": time", spec.substr(at + 1), 0.0, max_seconds);
  return f;
}

const CLI::Validator& not_empty() {
  static const CLI::Validator check(
      [](std::string& v) { return v.empty() ? std::string("the value is empty") : std::string(); },
      "NOT EMPTY");
  return check;
}

CLI::Option* add_config_option(CLI::App* cmd, std::string* path) {
  return cmd->add_option("--config", *path, "The robot's YAML file (default: REEL II's)")
      ->check(not_empty());
}

const OptionNames& model_option_names() {
  static const OptionNames names = {
      {"n_links", "--links"}, {"drag", "--drag"}, {"mu_perp", "--mu-perp"}, {"mu_par", "--mu-par"}};
  return names;
}

void add_model_options(CLI::App* cmd, model::EelParameters* params, std::string* drag) {
  add_integer_option(cmd, "--links", &params->n_links, 3, model::kMaxLinks, "Number of links");
  add_choice_option(cmd, "--drag", drag, {"linear", "quadratic"},
                    "Drag law: linear (planning model) or quadratic (paper eq. 1)");
  add_real_option(cmd, "--mu-perp", &params->mu_perp, 0.0, model::kMaxDrag,
                  "Perpendicular drag coefficient");
  add_real_option(cmd, "--mu-par", &params->mu_par, 0.0, model::kMaxDrag,
                  "Parallel drag coefficient");
}

void finish_model_options(model::EelParameters* params, const std::string& drag) {
  with_option_names(model_option_names(), [&] {
    params->drag = model::drag_law_from_string(drag);
    params->validate();
  });
}

Eigen::VectorXd parse_vector_option(const std::string& text, const std::string& option) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // also a number beyond a double (1e400)
    throw std::invalid_argument(fmt::format("{} {} is not a JSON array of numbers: {}", option,
                                            as_typed(text), gait::json_error_text(e)));
  }
  Eigen::VectorXd v;
  with_option_names({{"value", option}}, [&] { v = gait::vector_from_json(j, "value"); });
  return v;
}

namespace {
// "a FIFO": what a file that exists but is neither regular, a folder nor a character device is.
std::string_view kind_of(std::filesystem::file_status status) {
  switch (status.type()) {
    case std::filesystem::file_type::fifo:
      return "a FIFO (named pipe)";
    case std::filesystem::file_type::socket:
      return "a socket";
    case std::filesystem::file_type::block:
      return "a block device";
    default:
      return "a special file";
  }
}

// A word too long to echo whole: its head, its tail (the file name of a path) and its length.
std::string abbreviate_word(std::string_view word) {
  constexpr std::size_t kHead = 30, kTail = 60;
  if (word.size() <= kHead + kTail + 3) return std::string(word);  // "..." would save nothing
  return fmt::format("{}...{} ({} characters)", word.substr(0, kHead),
                     word.substr(word.size() - kTail), word.size());
}
}  // namespace

void check_output_path(std::string_view option, const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty())
    throw std::invalid_argument(fmt::format("{} '' is empty: name the file to write", option));
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw std::invalid_argument(
        fmt::format("{} {} is a folder: name the file to write", option, as_typed(path)));
  const fs::path parent = fs::path(path).parent_path();
  const fs::path folder = parent.empty() ? fs::path(".") : parent;
  if (!fs::is_directory(folder, ec))
    throw std::invalid_argument(fmt::format("{} {}: there is no folder {}", option, as_typed(path),
                                            as_typed(folder.string())));
  // A FIFO, socket or block device would block or be no file at all; a character device
  // (/dev/null, /dev/stdout on a terminal) takes the output.
  const fs::file_status status = fs::status(path, ec);
  if (fs::exists(status) && !fs::is_regular_file(status) && !fs::is_character_file(status))
    throw std::invalid_argument(
        fmt::format("{} {} is {}, not a regular file: name the file to write", option,
                    as_typed(path), kind_of(status)));
  const bool exists = fs::exists(status);
  if (::access(exists ? path.c_str() : folder.c_str(), W_OK) != 0)
    throw std::invalid_argument(fmt::format("{} {}: cannot write {}: {}", option, as_typed(path),
                                            exists ? "the file" : "in " + as_typed(folder.string()),
                                            std::strerror(errno)));
}

std::string error_line(std::string_view message) {
  constexpr std::size_t kLongestWord = 200;
  std::string line;
  std::size_t start = 0;
  while (start < message.size()) {
    const std::size_t end = std::min(message.find_first_of(" \t\r\n", start), message.size());
    std::string_view word = message.substr(start, end - start);
    if (word.size() <= kLongestWord) {
      line += word;
    } else {  // the punctuation that ends the word stays: "'xxx...' (5002 characters);"
      const std::size_t kept = word.find_last_not_of(",;:.") + 1;
      line += abbreviate_word(word.substr(0, kept));
      line += word.substr(kept);
    }
    if (end < message.size()) line += ' ';
    start = end + 1;
  }
  return line;
}

namespace {
[[noreturn]] void stdout_failed() {
  const int error = errno;
  std::clearerr(stdout);
  throw std::runtime_error(
      fmt::format("cannot write the results to stdout: {}", std::strerror(error)));
}
}  // namespace

namespace {
// Whether a and b are one regular file (or would be: the same path, once made absolute).
/// Where `path` leads: its links followed, also a link to a file not made yet (whose target
/// weakly_canonical, which follows only existing paths, would not reach), ".." and "."
/// resolved, absolute.
std::filesystem::path resolved_path(const std::string& path) {
  namespace fs = std::filesystem;
  fs::path p = fs::absolute(path);
  for (int hops = 0; hops < 40; ++hops) {  // the kernel's own bound on a chain of links
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(p, ec))) break;
    const fs::path target = fs::read_symlink(p, ec);
    if (ec) break;
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(p, ec);
  return ec ? p.lexically_normal() : c;
}

bool same_file(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  std::error_code ea, eb;
  const fs::file_status sa = fs::status(a, ea), sb = fs::status(b, eb);
  if (fs::exists(sa) && fs::exists(sb)) {
    if (!fs::is_regular_file(sa) || !fs::is_regular_file(sb)) return false;  // /dev/null twice
    std::error_code ec;
    return fs::equivalent(a, b, ec) && !ec;
  }
  // One or both not there yet: the same place by their resolved paths ("n.x", "./n.x",
  // "a/../n.x" and a link to n.x are one file once written).
  return resolved_path(a) == resolved_path(b);
}
}  // namespace

void check_files_apart(const std::vector<NamedFile>& inputs,
                       const std::vector<NamedFile>& outputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const NamedFile& out = outputs[i];
    if (out.path.empty()) continue;
    const auto clash = [&](const NamedFile& other) {
      if (other.path.empty() || !same_file(out.path, other.path)) return;
      throw std::invalid_argument(
          fmt::format("{} {} is {} {}: it would be overwritten; name another file", out.name,
                      as_typed(out.path), other.name, as_typed(other.path)));
    };
    for (const NamedFile& in : inputs) clash(in);
    for (std::size_t j = 0; j < i; ++j) clash(outputs[j]);
  }
}

std::string signal_name(int signal) {
  switch (signal) {
    case SIGINT: return "Ctrl-C";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    case SIGQUIT: return "SIGQUIT";
    case SIGUSR1: return "SIGUSR1";
    case SIGUSR2: return "SIGUSR2";
    case SIGALRM: return "SIGALRM";
    default: return fmt::format("signal {}", signal);
  }
}

void write_stdout(std::string_view text) {
  const std::size_t written = std::fwrite(text.data(), 1, text.size(), stdout);
  if (written != text.size() || std::fflush(stdout) != 0) stdout_failed();
}

void flush_stdout() {
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) stdout_failed();
}

void print_json(const nlohmann::json& j) { write_stdout(j.dump(2) + "\n"); }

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
