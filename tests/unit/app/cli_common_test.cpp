#include "runtime/app/cli_common.h"

#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <sys/stat.h>

namespace anguilla::app {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(accepted)";
}

// Each input's error message from `error`, as a table: {input, expected message}.
void expect_errors(const std::function<std::string(const std::string&)>& error,
                   std::initializer_list<std::pair<std::string, std::string>> cases) {
  for (const auto& [input, expected] : cases) EXPECT_EQ(error(input), expected) << input;
}

TEST(ParseReal, TakesWholeFiniteNumbersInRange) {
  EXPECT_EQ(parse_real("--period", "6.5", 0.1, 1000.0), 6.5);
  EXPECT_EQ(parse_real("--period", "1e3", 0.1, 1000.0), 1000.0);
  EXPECT_EQ(parse_real("--period", "+0.1", 0.1, 1000.0), 0.1);
  EXPECT_EQ(parse_real("--x", "-2", -5.0, 5.0), -2.0);
}

TEST(ParseReal, RefusesEverythingElseNamingOptionAndValue) {
  const auto period = [](const std::string& text) {
    return error_of([&] { parse_real("--period", text, 0.1, 1000.0); });
  };
  expect_errors(period,
                {{"1e300", "--period 1e300 is out of range [0.1, 1000]"},
                 {"1e999", "--period 1e999 is out of range [0.1, 1000]"},
                 // Underflow: no double below 0.1 is 1e-400; say what it is.
                 {"1e-400", "--period 1e-400 is too small for a double (it would round to 0)"},
                 {"nan", "--period nan is not a finite number"},
                 {"inf", "--period inf is not a finite number"},
                 {"6.28x", "--period 6.28x is not a number"},  // trailing characters
                 {"0x10", "--period 0x10 is not a number"},
                 {" 5", "--period ' 5' is not a number"},
                 {"", "--period '' is not a number"},
                 {"--1", "--period --1 is not a number"}});
  EXPECT_EQ(error_of([] { parse_real("--x", "1", 0.0, std::numeric_limits<double>::max() / 2); }),
            "(accepted)");
  EXPECT_EQ(error_of([] { parse_real("--x", "-1", 0.0, std::numeric_limits<double>::max()); }),
            "--x -1 is out of range [0, 1.79769e+308]");  // a large bound, compactly
  const std::string long_text(70000, '7');
  EXPECT_LT(error_of([&] { parse_real("--x", long_text + "x", 0.0, 1.0); }).size(), 200u);
}

TEST(ParseInteger, IsStrictAndRangeChecked) {
  EXPECT_EQ(parse_integer("--steps", "128", 8, 1000000), 128);
  EXPECT_EQ(error_of([] { parse_integer("--steps", "-1", 8, 1000000); }),
            "--steps -1 is out of range [8, 1e+06]");
  EXPECT_EQ(error_of([] { parse_integer("--steps", "1.5", 8, 1000000); }),
            "--steps 1.5 is not an integer");
  EXPECT_EQ(error_of([] { parse_integer("--steps", "1e9", 8, 1000000); }),
            "--steps 1e9 is not an integer");
  EXPECT_EQ(error_of([] { parse_integer("--steps", "99999999999999999999", 8, 1000000); }),
            "--steps 99999999999999999999 is out of range [8, 1e+06]");
  EXPECT_EQ(error_of([] { parse_integer("ROS_DOMAIN_ID=", "999", 0, 232); }),
            "ROS_DOMAIN_ID=999 is out of range [0, 232]");
  EXPECT_EQ(parse_unsigned("--seed", "18446744073709551615"), 18446744073709551615ULL);
  EXPECT_EQ(error_of([] { parse_unsigned("--seed", "-1"); }),
            "--seed -1 is not a non-negative integer");
}

TEST(FieldNames, LibraryFieldsComeOutAsOptions) {
  const std::string what = error_of([] {
    with_option_names({{"steps_per_period", "--steps"}}, [] {
      throw model::FieldError("steps_per_period", "`steps_per_period` = 3 is too few");
    });
  });
  EXPECT_EQ(what, "--steps = 3 is too few");
  model::EelParameters params;
  params.mu_perp = 1e308;
  EXPECT_EQ(error_of([&] { finish_model_options(&params, "linear"); }),
            "--mu-perp = 1e+308 is out of range [0, 1000]");
  EXPECT_EQ(error_of([] { parse_vector_option("[0, 0, \"a\"]", "--z0"); }),
            "--z0[2] = \"a\" is not a number");
  EXPECT_NE(error_of([] { parse_vector_option("[1, 2", "--z0"); }).find("--z0 '[1, 2'"),
            std::string::npos);
}

TEST(OutputPath, FoldersEmptyNamesAndMissingFoldersAreRefused) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "anguilla_cli_common_test";
  fs::create_directories(dir);
  EXPECT_EQ(error_of([] { check_output_path("-o", ""); }),
            "-o '' is empty: name the file to write");
  EXPECT_NE(error_of([&] { check_output_path("-o", dir.string()); }).find("is a folder"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              check_output_path("-o", (dir / "no" / "x.png").string());
            }).find("there is no folder"),
            std::string::npos);
  EXPECT_EQ(error_of([&] { check_output_path("-o", (dir / "x.png").string()); }), "(accepted)");
  EXPECT_FALSE(fs::exists(dir / "x.png"));  // checking writes nothing
  fs::remove_all(dir);
}

// An output that exists must take a write and return: a FIFO would block the command for
// ever (no reader), so it is refused; character devices (/dev/null) take output.
TEST(OutputPath, FifosAreRefusedCharacterDevicesTaken) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "anguilla_cli_output_fifo_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string fifo = (dir / "ff").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(error_of([&] { check_output_path("--transcript", fifo); }),
            "--transcript " + fifo +
                " is a FIFO (named pipe), not a regular file: name the file to write");
  EXPECT_EQ(error_of([] { check_output_path("--junit", "/dev/null"); }), "(accepted)");
  fs::remove_all(dir);
}

TEST(IntegerList, EveryEntryIsStrictAndInRange) {
  EXPECT_EQ(parse_integer_list("--nodes", "1,2,3,4", 1, 127), (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(parse_integer_list("--nodes", "127", 1, 127), (std::vector<int>{127}));
  const auto nodes = [](const std::string& text) {
    return error_of([&] { parse_integer_list("--nodes", text, 1, 127); });
  };
  expect_errors(nodes, {{"0x1,2", "--nodes 0x1,2: entry 1 0x1 is not an integer"},
                        {"1,,3", "--nodes 1,,3: entry 2 '' is not an integer"},
                        {"1,2,", "--nodes 1,2,: entry 3 '' is not an integer"},
                        {"", "--nodes '': entry 1 '' is not an integer"},
                        {"1, 2", "--nodes '1, 2': entry 2 ' 2' is not an integer"},
                        {"1,200", "--nodes 1,200: entry 2 200 is out of range [1, 127]"}});
}

TEST(FaultSpec, PartsAreParsedStrictly) {
  const FaultSpec f = parse_fault_spec("stuck:2@1.5", "joint", 1, 4, 1e6);
  EXPECT_EQ(f.kind, "stuck");
  EXPECT_EQ(f.target, 2);
  EXPECT_EQ(f.seconds, 1.5);
  const auto fault = [](const std::string& spec) {
    return error_of([&] { parse_fault_spec(spec, "joint", 1, 4, 1e6); });
  };
  expect_errors(
      fault,
      {{"stuck:2@1:3", "--fault 'stuck:2@1:3': time 1:3 is not a number"},
       {"stuck:2@0x1", "--fault 'stuck:2@0x1': time 0x1 is not a number"},
       {"stuck:2@ 1", "--fault 'stuck:2@ 1': time ' 1' is not a number"},
       {"stuck:2@inf", "--fault 'stuck:2@inf': time inf is not a finite number"},
       {"stuck:2@-1", "--fault 'stuck:2@-1': time -1 is out of range [0, 1e+06]"},
       {"stuck: 2@1", "--fault 'stuck: 2@1': joint ' 2' is not an integer"},
       {"stuck:0x2@1", "--fault 'stuck:0x2@1': joint 0x2 is not an integer"},
       {"stuck:5@1", "--fault 'stuck:5@1': joint 5 is out of range [1, 4]"},
       {"stuck:2", "--fault 'stuck:2': expected KIND:joint@SECONDS"},
       {"stuck@1:2", "--fault 'stuck@1:2': expected KIND:joint@SECONDS"}});
  EXPECT_NE(fault("bogus:2@1").find("--fault 'bogus:2@1': unknown kind 'bogus' (one of: "),
            std::string::npos);
}

TEST(FilesApart, AnOutputMustNotBeAnInputOrAnotherOutput) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "anguilla_files_apart_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string mission = (dir / "m.lua").string(), link = (dir / "link.lua").string();
  std::ofstream(mission) << "eel.hold{seconds = 1}\n";
  fs::create_symlink(mission, link);
  const auto apart = [&](std::vector<NamedFile> in, std::vector<NamedFile> out) {
    return error_of([&] { check_files_apart(in, out); });
  };
  EXPECT_EQ(apart({{"the mission", mission}}, {{"--transcript", mission}}),
            "--transcript " + mission + " is the mission " + mission +
                ": it would be overwritten; name another file");
  // A link and another spelling are the same file.
  const std::string dotted = (dir / "." / "m.lua").string();
  EXPECT_EQ(apart({{"the mission", link}}, {{"--log", dotted}}),
            "--log " + dotted + " is the mission " + link +
                ": it would be overwritten; name another file");
  const std::string fresh = (dir / "new.jsonl").string();  // not there yet: by path
  const std::string fresh_too = (dir / "x" / ".." / "new.jsonl").string();
  EXPECT_EQ(apart({}, {{"--log", fresh}, {"--plot", fresh_too}}),
            "--plot " + fresh_too + " is --log " + fresh +
                ": it would be overwritten; name another file");
  EXPECT_EQ(apart({{"--config", ""}, {"the mission", mission}}, {{"--log", fresh},
                                                                 {"--plot", ""},
                                                                 {"--transcript", "/dev/null"},
                                                                 {"--junit", "/dev/null"}}),
            "(accepted)");  // not given, different files, a device twice
  fs::remove_all(dir);
}

TEST(ErrorLine, OneLineWithLongWordsCut) {
  EXPECT_EQ(error_line("--period 1e300 is out of range [0.1, 1000]"),
            "--period 1e300 is out of range [0.1, 1000]");
  EXPECT_EQ(error_line("a\nb\tc\r\nd"), "a b c  d");
  const std::string path = "/" + std::string(198, 'p');  // with ':' 200 characters: kept whole
  EXPECT_EQ(error_line(path + ": no such mission file"), path + ": no such mission file");
  const std::string value = "'" + std::string(5000, 'x') + "'";
  EXPECT_EQ(error_line("unknown topic " + value + "; known topics: pose"),
            "unknown topic '" + std::string(29, 'x') + "..." + std::string(59, 'x') +
                "' (5002 characters); known topics: pose");
  // A long path keeps its head and its file name, the part that tells which file it is.
  const std::string deep = "/srv/" + std::string(300, 'd') + "/missions/survey_north.lua";
  EXPECT_EQ(error_line(deep + ": no such mission file"),
            deep.substr(0, 30) + "..." + deep.substr(deep.size() - 60) + " (" +
                std::to_string(deep.size()) + " characters): no such mission file");
  EXPECT_NE(error_line(deep).find("/missions/survey_north.lua"), std::string::npos);
  // Punctuation only, or a word just over the limit of mostly punctuation, is kept whole.
  const std::string dots(250, '.');
  EXPECT_EQ(error_line("a " + dots), "a " + dots);
}

// The one --config of every command: the file, or left out (empty: REEL II's); never "".
TEST(ConfigOption, NamesTheRobotFileAndRefusesAnEmptyValue) {
  std::string config;
  CLI::App app;
  const CLI::Option* option = add_config_option(&app, &config);
  EXPECT_EQ(option->get_name(), "--config");
  EXPECT_EQ(option->get_description(), "The robot's YAML file (default: REEL II's)");
  app.parse(std::vector<std::string>{});
  EXPECT_EQ(config, "");
  EXPECT_THROW(app.parse(std::vector<std::string>{"", "--config"}), CLI::ValidationError);
  app.parse(std::vector<std::string>{"r.yaml", "--config"});  // CLI11: reversed argv
  EXPECT_EQ(config, "r.yaml");
}

TEST(NotEmpty, AnEmptyValueIsAnErrorNotLeftOut) {
  std::string config = "default";
  CLI::App app;
  app.add_option("--config", config)->check(not_empty());
  EXPECT_THROW(app.parse(std::vector<std::string>{"", "--config"}), CLI::ValidationError);
  EXPECT_EQ(config, "default");
  app.parse(std::vector<std::string>{"r.yaml", "--config"});  // CLI11: reversed argv
  EXPECT_EQ(config, "r.yaml");
}

}  // namespace
}  // namespace anguilla::app
