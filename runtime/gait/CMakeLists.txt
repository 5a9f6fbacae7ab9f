anguilla_add_library(gait
  SOURCES gait_limits.cpp fourier_basis.cpp gait.cpp gait_flow.cpp travelling_wave.cpp basis_solver.cpp sqp_finish.cpp primitive.cpp gait_file.cpp paper_reproduction.cpp
  DEPS anguilla_model Ceres::ceres Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt)
