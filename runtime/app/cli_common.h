#pragma once
/// \file
/// Pieces every `anguilla` subcommand shares: strictly parsed, range-checked numeric options,
/// model options, state parsing, checked output to stdout, the mapping of library field
/// names to options, and progress lines for work that takes more than a second.
///
/// Every numeric option is read by parse_real / parse_integer: the whole text must be the
/// number (no trailing characters, no hex, no inf/nan), finite and inside its range, else the
/// error names the option and the value as typed, and the range compactly:
///   add_real_option(cmd, "--period", &period, 0.1, 1000.0, "T");
///   $ anguilla gait wave --period 1e300
///   anguilla gait wave: error: --period 1e300 is out of range [0.1, 1000]

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <csignal>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "runtime/gait/gait_file.h"
#include "runtime/model/eel_parameters.h"
#include "runtime/model/field_error.h"

namespace anguilla::app {

/// A finite number in [lo, hi] parsed from all of `text` for option `option`. Throws
/// std::invalid_argument: "--period 'abc' is not a number", "--period nan is not a finite
/// number", "--period 1e300 is out of range [0.1, 1000]".
double parse_real(std::string_view option, std::string_view text, double lo, double hi);
/// An integer in [lo, hi] parsed from all of `text` (decimal, optional sign): "--steps '1.5'
/// is not an integer", "--steps -1 is out of range [8, 1e+06]".
std::int64_t parse_integer(std::string_view option, std::string_view text, std::int64_t lo,
                           std::int64_t hi);
/// A comma-separated list of integers in [lo, hi], every entry parsed by parse_integer: an
/// empty entry is an error too ("--nodes '1,,3': entry 2 '' is not an integer").
std::vector<int> parse_integer_list(std::string_view option, std::string_view text, int lo, int hi);
/// The same for unsigned 64-bit values (seeds): "-1" is refused, not wrapped around.
std::uint64_t parse_unsigned(std::string_view option, std::string_view text);

/// Options read with parse_real / parse_integer into `target` (left as it is when absent).
/// The help text gets the range and the default.
CLI::Option* add_real_option(CLI::App* cmd, const std::string& name, double* target, double lo,
                             double hi, const std::string& help);
CLI::Option* add_real_option(CLI::App* cmd, const std::string& name, std::optional<double>* target,
                             double lo, double hi, const std::string& help);
CLI::Option* add_integer_option(CLI::App* cmd, const std::string& name, int* target, int lo, int hi,
                                const std::string& help);
/// An option read with parse_integer_list into `target` (left as it is when absent).
CLI::Option* add_integer_list_option(CLI::App* cmd, const std::string& name,
                                     std::vector<int>* target, int lo, int hi,
                                     const std::string& help);
CLI::Option* add_unsigned_option(CLI::App* cmd, const std::string& name, std::uint64_t* target,
                                 const std::string& help);
/// A string option that must be one of `choices`: "--drag 'cubic' is not one of: linear,
/// quadratic".
CLI::Option* add_choice_option(CLI::App* cmd, const std::string& name, std::string* target,
                               std::vector<std::string> choices, const std::string& help);

/// A simulated fault given on the command line, "KIND:TARGET@SECONDS" (--fault stuck:2@1.5).
struct FaultSpec {
  std::string kind;      ///< one of sim::fault_kinds()
  int target = 0;        ///< a joint (anguilla run) or a node id (anguilla sim)
  double seconds = 0.0;  ///< when, after the start
};
/// Parses `spec` strictly, every part with parse_integer / parse_real (no blanks, hex or
/// trailing characters): a known kind, `target_name` ("joint", "node") in [lo, hi], seconds in
/// [0, max_seconds]. Errors quote the spec: "--fault 'stuck:2@1:3': time 1:3 is not a number".
FaultSpec parse_fault_spec(const std::string& spec, std::string_view target_name, int lo, int hi,
                           double max_seconds);

/// The check of a string option whose value names something (a file, a mission, a robot
/// config): an empty value is an error ("--config: the value is empty"), never "left out",
/// which would fall back to a default silently (the -o "" class, issue 10).
const CLI::Validator& not_empty();

/// Adds --config FILE, the robot's YAML file, to `cmd` (refusing an empty value); `path`
/// stays empty when it is left out (REEL II's built-in file). One declaration for every
/// command that takes it (run, check, test, teleop, sim).
CLI::Option* add_config_option(CLI::App* cmd, std::string* path);

/// Library field name -> the option that sets it ("steps_per_period" -> "--steps").
using OptionNames = std::map<std::string, std::string, std::less<>>;
/// The model's fields as add_model_options names them.
const OptionNames& model_option_names();
/// Runs `work`; a model::FieldError from the libraries comes out as std::invalid_argument
/// with the options' names in place of the fields' ("--steps = 3 ..." for steps_per_period).
template <typename Work>
void with_option_names(const OptionNames& names, Work&& work) {
  try {
    work();
  } catch (const model::FieldError& e) {
    throw std::invalid_argument(e.render(names));
  }
}

/// Adds --links, --drag, --mu-perp, --mu-par to `cmd`, bound to `params`, with the model's
/// ranges (eel_parameters.h).
void add_model_options(CLI::App* cmd, model::EelParameters* params, std::string* drag);
/// Applies the drag string and validates (errors name the options).
void finish_model_options(model::EelParameters* params, const std::string& drag);

/// A JSON library error as one line (gait_file.h): for JSON given on the command line too.
using gait::json_error_text;

/// Parses a JSON array of numbers given on the command line ("--z0 '[0,0,...]'"); errors
/// name `option` and quote at most 60 characters of the text.
Eigen::VectorXd parse_vector_option(const std::string& text, const std::string& option);

/// Checks up front that `path` (given with `option`) names a file that can be written: not
/// empty, not a folder, in a folder that exists and is writable, and if it exists a regular
/// file or a character device (/dev/null), not a FIFO that would block the command for ever.
/// Throws std::invalid_argument ("-o /tmp is a folder: name the file to write"). The write
/// itself is checked again.
void check_output_path(std::string_view option, const std::string& path);

/// An error message as the one stderr line a command prints: line breaks and tabs become
/// spaces, and any word (a run without spaces) longer than 200 characters, a value or name
/// the user typed or a file held, is cut to its first 30 and last 60 characters and its length
/// (a path keeps its file name), whichever message it came through (a 5 KB --do, -p, --name or
/// topic is not echoed back whole):
///   error_line("unknown topic 'xxx...x'")   "unknown topic 'xxx...xxx...x' (5002 characters)"
std::string error_line(std::string_view message);

/// A file a command reads or writes, and how a message names it: an option ("--log") or a
/// role ("the mission").
struct NamedFile {
  std::string name;
  std::string path;
};
/// Throws std::invalid_argument if an output is the same file as an input or as another
/// output (by path, or by inode when it exists: links and "./x" count), before anything is
/// written: `run m.lua --transcript m.lua` truncated the mission, `gait plot g.json -o g.json`
/// overwrote the gait, `--log x --plot x` lost the log. Devices (/dev/null) may be shared.
///   "--transcript m.lua is the mission m.lua: it would be overwritten; name another file"
/// Empty paths are skipped (options not given).
void check_files_apart(const std::vector<NamedFile>& inputs, const std::vector<NamedFile>& outputs);

/// The signals that end a command in a controlled way (run, a mission): each brings the robot
/// to its controlled stop and the run log to its summary first (SIGHUP: an ssh connection that
/// drops; SIGQUIT, SIGUSR1/2, SIGALRM end the process by default too).
inline constexpr int kStoppingSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2,
                                           SIGALRM};
/// "Ctrl-C" for SIGINT, else "SIGHUP" and the like.
std::string signal_name(int signal);

/// Writes `text` to stdout and flushes; throws std::runtime_error if that fails (a full disk,
/// /dev/full, a closed pipe): results that were not written are an error, not a success.
void write_stdout(std::string_view text);
/// Flushes stdout; throws the same error as write_stdout if anything printed to it (printf
/// included) did not reach it.
void flush_stdout();
/// Prints one JSON document (pretty) to stdout with write_stdout.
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
