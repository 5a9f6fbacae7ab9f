#include "runtime/gait/gait_ranges.h"

#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "runtime/gait/gait.h"
#include "runtime/gait/gait_file.h"
#include "runtime/gait/gait_flow.h"
#include "runtime/gait/primitive.h"

namespace anguilla::gait {
namespace {

const model::EelParameters kReel;

// A gait file as solve writes it, with the wave as its gait.
GaitFile wave_file(int periods, int steps_per_period) {
  const auto wave = travelling_wave(kReel, Primitive::kForward, 5, kPaperPeriod);
  GaitFile file;
  file.gait = wave.gait;
  file.z0 = rest_state(kReel, wave.shape0);
  file.z_target = file.zT = file.component_error = file.z0;
  file.weights = Eigen::VectorXd::Ones(file.z0.size());
  file.periods = periods;
  file.steps_per_period = steps_per_period;
  return file;
}

std::string field_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const model::FieldError& e) {
    return e.field();
  }
  return "(accepted)";
}

// The defaults every command uses are inside the shared ranges at both ends of the period
// range, for the solver's coarse model too: a solve's own choices never make a refused file.
TEST(GaitLimits, DefaultStepsAreInsideTheRangesForEveryPeriod) {
  for (double period : {kMinPeriod, 1.0, kPaperPeriod, 100.0, kMaxPeriod}) {
    EXPECT_NO_THROW(check_integration(period, 1, default_steps_per_period(period))) << period;
    for (model::Integrator m :
         {model::Integrator::kRk4, model::Integrator::kRk6, model::Integrator::kRk8})
      EXPECT_NO_THROW(check_integration(period, 1, default_steps_per_period(period, m), m))
          << period << " " << model::to_string(m);
    EXPECT_NO_THROW(
        check_integration(period, 1, default_steps_per_period(period, model::Integrator::kRk4, 0.5),
                          model::Integrator::kRk4))
        << period;
  }
  // rk8 takes steps up to 2 pi / 32, rk4 and rk6 up to 2 pi / 64.
  EXPECT_NO_THROW(check_integration(kPaperPeriod, 1, 32));
  EXPECT_EQ(field_of([] { check_integration(kPaperPeriod, 1, 31); }), "steps_per_period");
  EXPECT_EQ(field_of([] { check_integration(kPaperPeriod, 1, 32, model::Integrator::kRk4); }),
            "steps_per_period");
  EXPECT_EQ(field_of([] { check_integration(kPaperPeriod, 1, 63, model::Integrator::kRk6); }),
            "steps_per_period");
  EXPECT_EQ(field_of([] { check_integration(kPaperPeriod, 0, 128); }), "periods");
  EXPECT_EQ(field_of([] { check_integration(kPaperPeriod, 1000, 1000); }), "periods");
  EXPECT_EQ(field_of([] { check_integration(kPaperPeriod, 1, 0); }), "steps_per_period");
  EXPECT_EQ(field_of([] { check_basis(0, 1.0); }), "harmonics");
  EXPECT_EQ(field_of([] { check_basis(5, 1e300); }), "period");
}

// The flow, the generic simulation and the gait file refuse the same values.
TEST(GaitLimits, FlowSimulationAndFileShareTheRanges) {
  const auto wave = travelling_wave(kReel, Primitive::kForward, 5, kPaperPeriod);
  const Eigen::VectorXd z0 = rest_state(kReel, wave.shape0);
  for (const auto& [periods, steps] : {std::pair{1, 31}, {2000, 128}, {1000, 1000}, {1, 0}}) {
    SimulationOptions options;
    options.periods = periods;
    options.steps_per_period = steps;
    const std::string flow_field =
        field_of([&] { GaitFlow(kReel, wave.gait.basis, periods, steps); });
    const std::string simulate_field =
        steps == 0 ? flow_field : field_of([&] { simulate_gait(kReel, wave.gait, z0, options); });
    nlohmann::json j = to_json(wave_file(periods, steps == 0 ? -1 : steps));
    if (steps == 0) j["steps_per_period"] = 0;
    const std::string file_field = field_of([&] { gait_file_from_json(j); });
    EXPECT_NE(flow_field, "(accepted)") << periods << " x " << steps;
    EXPECT_EQ(flow_field, simulate_field) << periods << " x " << steps;
    EXPECT_EQ(flow_field, file_field) << periods << " x " << steps;
  }
}

TEST(GaitLimits, StatesAlphaAndTargetsAreChecked) {
  Eigen::VectorXd z = Eigen::VectorXd::Zero(10);
  EXPECT_NO_THROW(check_state("z0", z, kReel));
  z[0] = 1e308;
  EXPECT_EQ(field_of([&] { check_state("z0", z, kReel); }), "z0");
  EXPECT_EQ(field_of([&] { check_state("z0", Eigen::VectorXd::Zero(9), kReel); }), "z0");
  z.setZero();
  z[6] = 4.0;  // a joint beyond pi
  EXPECT_EQ(field_of([&] { check_state("z0", z, kReel); }), "z0");
  EXPECT_EQ(field_of([] { check_alpha(Eigen::VectorXd::Constant(3, 1e300)); }), "alpha");
  PrimitiveRequest far;
  far.distance = 1e308;
  EXPECT_EQ(field_of([&] { make_primitive_problem(kReel, far); }), "distance");
  PrimitiveRequest spin;
  spin.primitive = Primitive::kTurn;
  spin.angle = 1e10;
  EXPECT_EQ(field_of([&] { make_primitive_problem(kReel, spin); }), "angle");
}

// What would not read back is not written: write_gait_file runs the reader's checks first.
TEST(GaitLimits, AGaitFileThatWouldNotReadBackIsNotWritten) {
  GaitFile file = wave_file(1, 16);  // a step of 0.39: refused by every reader
  const auto path = std::filesystem::temp_directory_path() / "anguilla_unreadable_gait.json";
  std::filesystem::remove(path);
  EXPECT_THROW(write_gait_file(path.string(), file), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(path));
  file.steps_per_period = 128;
  write_gait_file(path.string(), file);
  EXPECT_NO_THROW(read_gait_file(path.string()));
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace anguilla::gait
