anguilla_add_library(model
  SOURCES eel_parameters.cpp
  DEPS Eigen3::Eigen fmt::fmt)
