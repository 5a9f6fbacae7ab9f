#pragma once
// A random periodic joint input for model tests: u_j(t) = sum_f a_jf sin(f t) + b_jf cos(f t)
// and its exact integral r_j(t) = r0_j + sum_f a_jf (1 - cos f t) / f + b_jf sin(f t) / f.

#include <cmath>
#include <random>
#include <vector>

namespace anguilla::model::testing {

struct PeriodicInput {
  int joints;
  int harmonics;
  std::vector<double> a, b, r0;

  PeriodicInput(int joints_, int harmonics_, unsigned seed, double amplitude = 0.4)
      : joints(joints_), harmonics(harmonics_) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> dist(-amplitude, amplitude);
    for (int k = 0; k < joints * harmonics; ++k) {
      a.push_back(dist(rng));
      b.push_back(dist(rng));
    }
    for (int j = 0; j < joints; ++j) r0.push_back(dist(rng));
  }

  void velocity(double t, double* u) const {
    for (int j = 0; j < joints; ++j) {
      u[j] = 0.0;
      for (int f = 1; f <= harmonics; ++f)
        u[j] +=
            a[j * harmonics + f - 1] * std::sin(f * t) + b[j * harmonics + f - 1] * std::cos(f * t);
    }
  }
  void shape(double t, double* r) const {
    for (int j = 0; j < joints; ++j) {
      r[j] = r0[j];
      for (int f = 1; f <= harmonics; ++f)
        r[j] += a[j * harmonics + f - 1] * (1.0 - std::cos(f * t)) / f +
                b[j * harmonics + f - 1] * std::sin(f * t) / f;
    }
  }
  PeriodicInput mirrored() const {
    PeriodicInput m = *this;
    for (double& v : m.a) v = -v;
    for (double& v : m.b) v = -v;
    for (double& v : m.r0) v = -v;
    return m;
  }
};

}  // namespace anguilla::model::testing
