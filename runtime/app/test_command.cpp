// `anguilla test FILE.lua...`: mission tests against the simulated driver, each test alone on a
// fresh simulated eel; with -j N, the tests run in up to N processes of their own (this binary
// again, one test each), and the output, the JUnit report and the transcript come out in the
// order and form of -j 1.
#include <fcntl.h>
#include <sched.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "runtime/app/cli_common.h"
#include "runtime/app/commands.h"
#include "runtime/app/mission_commands.h"
#include "runtime/app/python_script.h"
#include "runtime/app/session_backend.h"
#include "runtime/mission/test_report.h"
#include "runtime/mission/test_runner.h"
#include "runtime/mission/transcript.h"
#include "runtime/model/fnv1a.h"
#include "runtime/model/printable_text.h"

extern char** environ;

namespace anguilla::app {

using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr int kMaxJobs = 256;

struct TestArgs {
  std::vector<std::string> files;
  std::vector<std::string> params;
  std::string junit, transcript;
  std::optional<std::uint64_t> seed;
  bool realtime = false;
  std::optional<int> jobs;  ///< unset: the cores this process may run on
  /// A child of -j N: run these tests of the one file and write their results here.
  std::vector<std::size_t> case_indices;
  std::string case_report;
  RunSessionOptions session;
};

/// The cores this process may run on (taskset and cgroups' cpusets count).
int available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return 1;
}

/// A test's seed from --seed S and the test's name alone (FNV-1a of the name, mixed with S by
/// splitmix64), so that a test's noise does not depend on which other tests ran, or in which
/// process.
std::uint64_t test_seed(std::uint64_t seed, const std::string& name) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ull + model::fnv1a(name);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

/// A backend per test run: its own session on the simulated eel (stepped, or real time with
/// --realtime), no DDS, quiet.
mission::BackendFactory backend_factory(const TestArgs& a) {
  RunSessionOptions o = a.session;
  o.sim = true;
  o.fast = !a.realtime;
  o.no_dds = true;
  o.quiet = true;
  const std::optional<std::uint64_t> seed = a.seed;
  return [o, seed](const std::string& name) -> std::unique_ptr<mission::MissionBackend> {
    RunSessionOptions mine = o;
    if (seed) mine.seed = test_seed(*seed, name);
    struct Owned final : mission::MissionBackend {
      explicit Owned(const RunSessionOptions& o) : sb(std::make_unique<SessionBackend>(o)) {
        sb->quiet = true;
      }
      std::unique_ptr<SessionBackend> sb;
      mission::MissionBackend& b() { return sb->backend; }
      std::uint64_t start_motion(const mission::MotionRequest& r) override {
        return b().start_motion(r);
      }
      std::optional<mission::MotionResult> wait_motion(std::uint64_t id, double s) override {
        return b().wait_motion(id, s);
      }
      void stop(const std::string& r) override { b().stop(r); }
      void quick_stop(const std::string& r) override { b().quick_stop(r); }
      void pause() override { b().pause(); }
      void resume() override { b().resume(); }
      mission::EelState state() override { return b().state(); }
      double now() override { return b().now(); }
      void log(const std::string& l, const std::string& m, const std::string& w) override {
        b().log(l, m, w);
      }
      void checkpoint(const std::string& n, const std::string& w) override {
        b().checkpoint(n, w);
      }
      std::optional<mission::EelState> truth() override { return b().truth(); }
      void inject_fault(const mission::FaultRequest& f) override { b().inject_fault(f); }
      void disturb(const mission::DisturbRequest& d) override { b().disturb(d); }
    };
    return std::make_unique<Owned>(mine);
  };
}

json case_json(const mission::TestCaseResult& c) {
  return {{"name", c.name},
          {"verdict", mission::to_string(c.verdict)},
          {"message", c.message},
          {"traceback", c.traceback},
          {"seconds", c.seconds},
          {"expectations", c.expectations},
          {"log_lines", c.log_lines}};
}

mission::TestCaseResult case_from_json(const json& j) {
  mission::TestCaseResult c;
  c.name = j.at("name").get<std::string>();
  const std::string v = j.at("verdict").get<std::string>();
  c.verdict = v == mission::to_string(mission::TestVerdict::kPassed)   ? mission::TestVerdict::kPassed
              : v == mission::to_string(mission::TestVerdict::kFailed) ? mission::TestVerdict::kFailed
                                                                        : mission::TestVerdict::kError;
  c.message = j.at("message").get<std::string>();
  c.traceback = j.at("traceback").get<std::string>();
  c.seconds = j.at("seconds").get<double>();
  c.expectations = j.at("expectations").get<int>();
  c.log_lines = j.at("log_lines").get<std::vector<std::string>>();
  return c;
}

/// A result as the JSON a child of -j N hands over (invalid UTF-8 replaced), so that -j 1
/// prints and reports exactly what -j N does.
mission::TestCaseResult as_reported(const mission::TestCaseResult& c) {
  return case_from_json(
      json::parse(case_json(c).dump(-1, ' ', false, json::error_handler_t::replace)));
}

/// One test's lines; names and messages printable (model/printable_text.h): a test named
/// "x\nPASS other" prints as one line, never as a second verdict.
void print_case(const std::string& file, const mission::TestCaseResult& c) {
  const bool ok = c.verdict == mission::TestVerdict::kPassed;
  std::printf("%-6s %s: %s (%.1f s)%s%s\n",
              ok ? "PASS" : (c.verdict == mission::TestVerdict::kFailed ? "FAIL" : "ERROR"),
              model::printable(file).c_str(), model::printable(c.name).c_str(), c.seconds,
              c.message.empty() ? "" : "\n       ", model::printable(c.message).c_str());
  std::fflush(stdout);
}

// Interrupted (SIGINT, SIGTERM) while tests run: the tests' own processes are ended, what had
// finished is printed and reported, the rest is named.
std::atomic<int> g_test_signal{0};
extern "C" void on_test_signal(int signal) { g_test_signal = signal; }

std::string read_whole(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The child of -j N: some tests of one file, each result as one JSON line in a.case_report.
int run_some_cases(const TestArgs& a) {
  if (a.files.size() != 1)
    throw std::invalid_argument("--internal-cases runs tests of one file");
  if (a.case_report.empty()) throw std::invalid_argument("--internal-cases needs --internal-report");
  const mission::MissionOptions mo = test_file_options(a.files[0], a.params);
  const mission::BackendFactory factory = backend_factory(a);
  std::unique_ptr<mission::Transcript> transcript;
  if (!a.transcript.empty()) transcript = std::make_unique<mission::Transcript>(a.transcript);
  const mission::TestListing listing = mission::list_tests(mo, factory);
  std::ofstream out(a.case_report, std::ios::trunc);
  for (std::size_t index : a.case_indices) {
    mission::TestCaseResult r;
    if (listing.error) {
      r = *listing.error;
    } else if (index >= listing.names.size()) {
      throw std::invalid_argument(fmt::format("--internal-cases {}: the file defines {} tests",
                                              index, listing.names.size()));
    } else {
      r = mission::run_test_case(mo, factory, listing, index, transcript.get());
    }
    out << json{{"index", index}, {"case", case_json(r)}}.dump(-1, ' ', false,
                                                               json::error_handler_t::replace)
        << "\n"
        << std::flush;
  }
  check_transcript(transcript.get());
  out.close();
  if (!out)
    throw std::runtime_error(fmt::format("{}: cannot write the tests' report", a.case_report));
  return 0;
}

/// Some tests of one file in a process of their own (-j N): every jobs-th test of the file.
struct Batch {
  std::size_t file = 0;
  std::vector<std::size_t> indices;
  fs::path report, out, err, transcript;
  pid_t pid = -1;
  bool done = false;
  std::map<std::size_t, mission::TestCaseResult> results;
  std::map<std::size_t, std::vector<json>> transcript_lines;  ///< per test, in order
  std::string stderr_text;
  bool stderr_shown = false;
};

/// A test's slot in the output: its file, its index, and the batch that runs it (or its
/// result already, for a file that does not load).
struct Slot {
  std::size_t file = 0, index = 0;
  std::string name;
  std::optional<std::size_t> batch;
  std::optional<mission::TestCaseResult> result;
};

std::vector<std::string> child_args(const TestArgs& a, const Batch& b) {
  std::string list;
  for (std::size_t i : b.indices) list += (list.empty() ? "" : ",") + std::to_string(i);
  std::vector<std::string> args = {"anguilla", "test", a.files[b.file], "--internal-cases", list,
                                   "--internal-report", b.report.string()};
  for (const std::string& p : a.params) args.insert(args.end(), {"-p", p});
  if (!a.session.config_path.empty()) args.insert(args.end(), {"--config", a.session.config_path});
  if (a.seed) args.insert(args.end(), {"--seed", std::to_string(*a.seed)});
  if (a.realtime) args.push_back("--realtime");
  if (!a.transcript.empty()) args.insert(args.end(), {"--transcript", b.transcript.string()});
  return args;
}

pid_t spawn(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  std::vector<char*> argv;
  for (const std::string& s : args) argv.push_back(const_cast<char*>(s.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0)
    throw std::runtime_error(
        fmt::format("cannot start a test process (/proc/self/exe): {}", std::strerror(rc)));
  return pid;
}

/// What a child left behind: its tests' results, and an error case for each test it did not
/// report, saying how the process ended.
void collect(Batch& b, int status, const std::vector<Slot>& slots) {
  b.stderr_text = read_whole(b.err);
  {
    std::ifstream in(b.report);
    for (std::string line; std::getline(in, line);) {
      const json j = json::parse(line, nullptr, false);
      if (!j.is_object() || !j.contains("index") || !j.contains("case")) continue;
      try {
        b.results[j["index"].get<std::size_t>()] = case_from_json(j["case"]);
      } catch (const std::exception&) {
        // A torn line: that test counts as unreported.
      }
    }
  }
  if (!b.transcript.empty()) {
    std::ifstream in(b.transcript);
    std::optional<std::size_t> current;
    for (std::string line; std::getline(in, line);) {
      const json j = json::parse(line, nullptr, false);
      if (!j.is_object()) continue;
      if (j.value("kind", "") == "test" && j.value("event", "") == "start")
        current = j.value("index", std::size_t{0});
      if (current) b.transcript_lines[*current].push_back(j);
    }
  }
  std::string last = b.stderr_text;
  while (!last.empty() && last.back() == '\n') last.pop_back();
  if (const auto nl = last.rfind('\n'); nl != std::string::npos) last = last.substr(nl + 1);
  const std::string how =
      WIFSIGNALED(status)
          ? fmt::format("the test's process was killed by signal {} ({})", WTERMSIG(status),
                        strsignal(WTERMSIG(status)))
          : fmt::format("the test's process exited {} without its result{}{}",
                        WIFEXITED(status) ? WEXITSTATUS(status) : -1, last.empty() ? "" : ": ",
                        last);
  for (std::size_t i : b.indices) {
    if (b.results.count(i)) continue;
    mission::TestCaseResult r;
    for (const Slot& s : slots)
      if (s.file == b.file && s.index == i) r.name = s.name;
    r.verdict = mission::TestVerdict::kError;
    r.message = how;
    b.results[i] = r;
  }
  b.done = true;
}

int run_tests(const TestArgs& a) {
  if (!a.case_indices.empty()) return run_some_cases(a);
  if (!a.junit.empty()) check_output_path("--junit", a.junit);
  if (!a.transcript.empty()) check_output_path("--transcript", a.transcript);
  std::vector<NamedFile> inputs = {{"--config", a.session.config_path}};
  for (const std::string& file : a.files) inputs.push_back({"the test file", file});
  check_files_apart(inputs, {{"--junit", a.junit}, {"--transcript", a.transcript}});
  std::vector<mission::MissionOptions> options;
  for (const std::string& file : a.files) options.push_back(test_file_options(file, a.params));

  int jobs = a.jobs.value_or(available_cores());
  // The tests' own processes report through files in a private temporary folder; where none
  // can be made (a read-only root without a writable TMPDIR) they run in this process.
  std::unique_ptr<PrivateTempDir> tmp;
  if (jobs > 1) {
    try {
      tmp = std::make_unique<PrivateTempDir>();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "anguilla test: %s; running the tests in this process (-j 1)\n",
                   e.what());
      jobs = 1;
    }
  }
  const mission::BackendFactory factory = backend_factory(a);
  std::unique_ptr<mission::Transcript> transcript;
  if (!a.transcript.empty()) transcript = std::make_unique<mission::Transcript>(a.transcript);
  std::vector<mission::TestFileResult> results(a.files.size());
  int passed = 0, failed = 0;
  auto count = [&](const mission::TestCaseResult& c) {
    (c.verdict == mission::TestVerdict::kPassed ? passed : failed) += 1;
  };

  if (jobs == 1) {
    // Each test printed (and flushed) as it ends: an interruption keeps what had finished.
    for (std::size_t f = 0; f < a.files.size(); ++f) {
      results[f].path = a.files[f];
      const mission::TestListing listing =
          mission::list_tests(options[f], factory, transcript.get());
      auto take = [&](const mission::TestCaseResult& raw) {
        const mission::TestCaseResult c = as_reported(raw);
        count(c);
        print_case(a.files[f], c);
        results[f].cases.push_back(c);
        results[f].seconds += c.seconds;
      };
      if (listing.error) take(*listing.error);
      for (std::size_t i = 0; i < listing.names.size(); ++i)
        take(mission::run_test_case(options[f], factory, listing, i, transcript.get()));
    }
  } else {
    // The tests of every file, listed here (in order, with the transcript's listing lines),
    // then run in batches of every jobs-th test of a file, up to `jobs` processes at a time;
    // each test is printed once it and every test before it ended.
    std::vector<Slot> slots;
    std::vector<Batch> batches;
    std::vector<std::vector<json>> listing_lines(a.files.size());
    for (std::size_t f = 0; f < a.files.size(); ++f) {
      results[f].path = a.files[f];
      // The listing's transcript lines go out before the file's first test, as with -j 1.
      std::vector<json>& lines = listing_lines[f];
      mission::Transcript listing_transcript(
          [&lines](const std::string& line) { lines.push_back(json::parse(line)); });
      const mission::TestListing listing = mission::list_tests(
          options[f], factory, transcript ? &listing_transcript : nullptr);
      if (listing.error) {
        slots.push_back({f, 0, listing.error->name, std::nullopt, listing.error});
        continue;
      }
      const std::size_t n = listing.names.size();
      const std::size_t groups = std::min<std::size_t>(n, static_cast<std::size_t>(jobs));
      const std::size_t first = batches.size();
      for (std::size_t g = 0; g < groups; ++g) {
        Batch b;
        b.file = f;
        const std::string stem = fmt::format("{}.{}", f, g);
        b.report = tmp->path() / (stem + ".report.jsonl");
        b.out = tmp->path() / (stem + ".out");
        b.err = tmp->path() / (stem + ".err");
        if (transcript) b.transcript = tmp->path() / (stem + ".transcript.jsonl");
        batches.push_back(std::move(b));
      }
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t batch = first + i % groups;
        batches[batch].indices.push_back(i);
        slots.push_back({f, i, listing.names[i], batch, std::nullopt});
      }
    }
    std::size_t next_to_start = 0, next_to_print = 0;
    int running = 0;
    // SIGINT / SIGTERM end the run, not this process at once: the tests' processes are ended
    // (they would run on as orphans), what finished is printed and reported, the rest named.
    struct sigaction action {};
    action.sa_handler = on_test_signal;
    sigemptyset(&action.sa_mask);  // no SA_RESTART: waitpid returns EINTR
    struct sigaction old_int {}, old_term {};
    sigaction(SIGINT, &action, &old_int);
    sigaction(SIGTERM, &action, &old_term);
    auto end_children = [&] {
      for (Batch& b : batches)
        if (b.pid > 0 && !b.done) ::kill(b.pid, SIGTERM);
      for (Batch& b : batches) {
        if (b.pid <= 0 || b.done) continue;
        int status = 0;
        while (::waitpid(b.pid, &status, 0) < 0 && errno == EINTR) {
        }
        collect(b, status, slots);
        for (auto& [index, r] : b.results)
          if (r.verdict == mission::TestVerdict::kError &&
              r.message.starts_with("the test's process"))
            r.message = fmt::format("not finished: the run was interrupted ({})",
                                    strsignal(g_test_signal.load()));
      }
      running = 0;
      for (Slot& slot : slots)  // never started: named, not run
        if (slot.batch && !batches[*slot.batch].done) {
          Batch& b = batches[*slot.batch];
          for (std::size_t i : b.indices) {
            mission::TestCaseResult r;
            for (const Slot& t : slots)
              if (t.file == b.file && t.index == i) r.name = t.name;
            r.verdict = mission::TestVerdict::kError;
            r.message = fmt::format("not run: the run was interrupted ({})",
                                    strsignal(g_test_signal.load()));
            b.results[i] = r;
          }
          b.done = true;
        }
    };
    auto print_ready = [&] {
      while (next_to_print < slots.size()) {
        Slot& s = slots[next_to_print];
        if (s.batch && !batches[*s.batch].done) return;
        if (transcript && (next_to_print == 0 || slots[next_to_print - 1].file != s.file))
          for (const json& line : listing_lines[s.file]) transcript->relay(line);
        if (s.batch) {
          Batch& b = batches[*s.batch];
          if (!b.stderr_shown && !b.stderr_text.empty()) {
            std::fputs(b.stderr_text.c_str(), stderr);
            std::fflush(stderr);
          }
          b.stderr_shown = true;
          if (transcript)
            for (const json& line : b.transcript_lines[s.index]) transcript->relay(line);
          s.result = b.results.at(s.index);
        }
        ++next_to_print;
        count(*s.result);
        print_case(a.files[s.file], *s.result);
        results[s.file].cases.push_back(*s.result);
        results[s.file].seconds += s.result->seconds;
      }
    };
    while (next_to_print < slots.size()) {
      if (g_test_signal.load() != 0) {
        end_children();
        print_ready();
        break;
      }
      while (running < jobs && next_to_start < batches.size()) {
        Batch& b = batches[next_to_start++];
        b.pid = spawn(child_args(a, b), b.out, b.err);
        ++running;
      }
      print_ready();
      if (running == 0) continue;
      int status = 0;
      const pid_t pid = ::waitpid(-1, &status, 0);
      if (pid < 0) {
        if (errno == EINTR) continue;  // a signal: the loop's top ends the run
        throw std::runtime_error(fmt::format("waitpid: {}", std::strerror(errno)));
      }
      for (Batch& b : batches)
        if (b.pid == pid && !b.done) {
          collect(b, status, slots);
          --running;
        }
      print_ready();
    }
  }
  check_transcript(transcript.get());
  std::printf("%d passed, %d failed\n", passed, failed);
  flush_stdout();
  if (!a.junit.empty()) {
    try {
      mission::write_junit_file(a.junit, results);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(fmt::format("--junit {}", e.what()));
    }
  }
  if (const int signal = g_test_signal.load(); signal != 0) {
    std::fprintf(stderr, "anguilla test: interrupted (%s): the tests that had not ended are "
                 "reported as not finished or not run\n", strsignal(signal));
    return 128 + signal;
  }
  return failed == 0 && passed > 0 ? 0 : 1;
}

}  // namespace

void add_test_command(CLI::App& app) {
  auto a = std::make_shared<TestArgs>();
  CLI::App* cmd = app.add_subcommand(
      "test", "Run mission tests (Lua files with test(\"name\", fn)) against the simulated driver");
  cmd->add_option("files", a->files, "Test files (.lua)")->required();
  cmd->add_option("-p,--param", a->params, "A test file parameter name=value (repeat)");
  cmd->add_option("--junit", a->junit, "Write a JUnit XML report here")->check(not_empty());
  cmd->add_option("--transcript", a->transcript,
                  "Write every test's transcript here (JSON lines, the tests in order)")
      ->check(not_empty());
  add_config_option(cmd, &a->session.config_path);
  cmd->add_option_function<std::string>(
      "--seed", [a](const std::string& text) { a->seed = parse_unsigned("--seed", text); },
      "Seed each test's simulated noise from this and the test's name, 0..2^64-1 (default: the "
      "robot file's sim.seed for every test)");
  cmd->add_option_function<std::string>(
      "-j,--jobs",
      [a](const std::string& text) {
        const std::uint64_t n = parse_unsigned("--jobs", text);
        if (n < 1 || n > kMaxJobs)
          throw CLI::ValidationError(
              "--jobs", fmt::format("{} is out of range: 1..{}", text, kMaxJobs));
        a->jobs = static_cast<int>(n);
      },
      fmt::format("Tests run in up to N processes at once, 1..{} (default: the cores this "
                  "process may use); output, verdicts and reports as with -j 1",
                  kMaxJobs));
  cmd->add_flag("--realtime", a->realtime,
                "The simulated driver in real time (as `run --sim`), not the stepped clock");
  // A child of -j N (not for users): some tests of one file, their results as JSON lines.
  cmd->add_option_function<std::string>(
         "--internal-cases",
         [a](const std::string& text) {
           std::size_t from = 0;
           while (from <= text.size()) {
             const std::size_t comma = std::min(text.find(',', from), text.size());
             a->case_indices.push_back(
                 parse_unsigned("--internal-cases", text.substr(from, comma - from)));
             from = comma + 1;
           }
         },
         "")
      ->group("");
  cmd->add_option("--internal-report", a->case_report, "")->group("");
  cmd->footer(
      "A test file gets the mission API plus expect.near(a, b, tol, what), expect.truth(),\n"
      "sim.fault{kind=, joint=, at=} and sim.disturb{...}; each test runs on a fresh simulated "
      "eel.\n"
      "Faults strike at their mission time, to the control cycle; on the stepped clock every "
      "run of a test\ngives the same result on any host (solves are capped by "
      "solver.max_jacobians, not by time).\n"
      "Exit code 0 only when every test passed.");
  cmd->callback([a] {
    const int code = run_tests(*a);
    if (code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace anguilla::app
