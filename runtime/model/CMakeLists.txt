anguilla_add_library(model
  SOURCES field_error.cpp number_text.cpp printable_text.cpp replace_file.cpp eel_parameters.cpp runge_kutta.cpp reduced_dynamics_jacobian.cpp joint_limits.cpp units.cpp
  DEPS Eigen3::Eigen fmt::fmt)
