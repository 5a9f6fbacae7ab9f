#include "runtime/gait/gait_file.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/file_size_limit.h"

namespace anguilla::gait {
namespace {

GaitFile sample() {
  GaitFile f;
  f.params.drag = model::DragLaw::kQuadratic;
  f.gait = Gait{FourierBasis(3, 2.0), 4, Eigen::VectorXd::LinSpaced(24, -1.0, 1.0)};
  f.z0 = Eigen::VectorXd::LinSpaced(10, 0.0, 0.9);
  f.z_target = f.z0 * 2.0;
  f.zT = f.z0 * 3.0;
  f.weights = Eigen::VectorXd::Ones(10);
  f.component_error = Eigen::VectorXd::Zero(10);
  f.wave_alpha = f.gait.alpha * 0.5;
  f.wave_z0 = f.z0;
  f.primitive = "turn";
  f.periods = 2;
  f.j = f.gait.cost();
  f.terminal_error = 3e-7;
  return f;
}

TEST(GaitFile, RoundTripsEveryField) {
  const GaitFile f = sample();
  const auto path = std::filesystem::temp_directory_path() / "anguilla_gait_file_test.json";
  write_gait_file(path.string(), f);
  const GaitFile g = read_gait_file(path.string());
  std::filesystem::remove(path);
  EXPECT_EQ(g.gait.alpha, f.gait.alpha);  // exact: JSON keeps doubles round-trippable
  EXPECT_EQ(g.gait.basis.harmonics(), 3);
  EXPECT_EQ(g.gait.basis.period(), 2.0);
  EXPECT_EQ(g.z0, f.z0);
  EXPECT_EQ(g.z_target, f.z_target);
  EXPECT_EQ(g.zT, f.zT);
  EXPECT_EQ(g.wave_alpha, f.wave_alpha);
  EXPECT_EQ(g.params.drag, model::DragLaw::kQuadratic);
  EXPECT_EQ(g.primitive, "turn");
  EXPECT_EQ(g.periods, 2);
  EXPECT_EQ(g.terminal_error, 3e-7);
}

// A write that fails half way (here: the file size limit, as a full disk would) leaves the
// earlier file as it was and no temporary file behind; the mode of the file is kept.
TEST(GaitFile, AFailedWriteLeavesTheEarlierFile) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "anguilla_gait_file_replace_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path path = dir / "g.json";
  std::ofstream(path) << "keep";
  fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  std::string error;
  testing::with_file_size_limit(100, [&] {  // a gait file has a few KB
    try {
      write_gait_file(path.string(), sample());
    } catch (const std::runtime_error& e) {
      error = e.what();
    }
  });
  EXPECT_EQ(error, path.string() + ": write failed: File too large (the file is as it was)");
  std::ifstream in(path);
  std::string kept;
  in >> kept;
  EXPECT_EQ(kept, "keep");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
  write_gait_file(path.string(), sample());  // without the limit: replaced, mode kept
  EXPECT_EQ(read_gait_file(path.string()).primitive, "turn");
  EXPECT_EQ(fs::status(path).permissions(),
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
  fs::remove_all(dir);
}

TEST(GaitFile, HasTheContractFieldNames) {
  const nlohmann::json j = to_json(sample());
  for (const char* key :
       {"alpha", "harmonics", "period", "z0", "z_target", "zT", "j", "terminal_error"})
    EXPECT_TRUE(j.contains(key)) << key;
}

TEST(GaitFile, MalformedFilesNameTheProblem) {
  nlohmann::json j = to_json(sample());
  j["alpha"][3] = "x";
  try {
    gait_file_from_json(j);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("alpha[3]"), std::string::npos) << e.what();
  }
  j = to_json(sample());
  j.erase("z0");
  EXPECT_THROW(gait_file_from_json(j), std::invalid_argument);
  j = to_json(sample());
  j["alpha"].erase(0);
  EXPECT_THROW(gait_file_from_json(j), std::invalid_argument);
  j = to_json(sample());
  j["model"]["mass"] = -1.0;
  EXPECT_THROW(gait_file_from_json(j), std::invalid_argument);
  // Wrong types and ranges name the field.
  const std::pair<const char*, nlohmann::json> bad[] = {
      {"periods", "x"},         {"periods", 1.7}, {"periods", 3e9}, {"harmonics", 1099511627776LL},
      {"steps_per_period", -5}, {"j", "a"},       {"primitive", 5}, {"success", 1}};
  for (const auto& [key, value] : bad) {
    j = to_json(sample());
    j[key] = value;
    try {
      gait_file_from_json(j);
      FAIL() << key << " = " << value.dump() << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
  j = to_json(sample());
  j["zT"].erase(0);
  EXPECT_THROW(gait_file_from_json(j), std::invalid_argument);

  const auto path = std::filesystem::temp_directory_path() / "anguilla_bad_gait.json";
  std::ofstream(path) << "{\n  \"alpha\": [1, 2,\n";
  try {
    read_gait_file(path.string());
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_NE(what.find("line"), std::string::npos) << what;
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace anguilla::gait
