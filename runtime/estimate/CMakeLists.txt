#runtime / estimate : the state estimator(an EKF on the reduced dynamics with late pose fixes).
anguilla_add_library(
    estimate SOURCES state_estimator.cpp DEPS anguilla_model Eigen3::Eigen fmt::fmt)
