anguilla_add_library(gait
  SOURCES fourier_basis.cpp gait.cpp
  DEPS anguilla_model Ceres::ceres nlohmann_json::nlohmann_json fmt::fmt)
