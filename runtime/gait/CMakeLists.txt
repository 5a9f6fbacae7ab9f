anguilla_add_library(gait
  SOURCES gait_ranges.cpp fourier_basis.cpp gait.cpp gait_flow.cpp travelling_wave.cpp basis_solver.cpp
          sqp_finish.cpp primitive.cpp gait_file.cpp paper_reproduction.cpp gait_limits.cpp
          plain_paper_method.cpp nominal_gaits.cpp
          gait_cache.cpp gait_service.cpp shape_limits.cpp
  DEPS anguilla_model Ceres::ceres Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt
       spdlog::spdlog Threads::Threads)
