anguilla_add_library(model
  SOURCES eel_parameters.cpp reduced_dynamics_jacobian.cpp joint_limits.cpp units.cpp
  DEPS Eigen3::Eigen fmt::fmt)
