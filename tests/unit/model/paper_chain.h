#pragma once
// An independent transcription of the paper's REEL II kinematics (Cortés et al., section 3),
// used by the model tests as a second opinion: world positions of the link centres written
// exactly as the paper's formula, 1-based links, with sg(i), f(i, k), h(i).

#include <cmath>

namespace anguilla::model::testing {

/// q = (x, y, theta, phi1, phi2, phi4, phi5). Writes link i's world centre and orientation
/// (i = 1..5) for any scalar type.
template <typename T>
void paper_link_pose(const T* q, int i, double d, T* xi, T* yi, T* thi) {
  using std::cos;
  using std::sin;
  const T x = q[0], y = q[1], th = q[2];
  // phi indexed 1..5 (phi[3] unused: the middle link carries the body frame).
  const T phi[6] = {T(0.0), q[3], q[4], T(0.0), q[5], q[6]};
  if (i == 3) {
    *xi = x;
    *yi = y;
    *thi = th;
    return;
  }
  const double sg = i < 3 ? -1.0 : 1.0;
  const int h = i < 3 ? 2 : 4;
  const int step = i < 3 ? -1 : 1;  // sum k = h(i) .. i walks away from the body link
  T px = x + sg * d * cos(th);
  T py = y + sg * d * sin(th);
  T angle = th;
  for (int k = h;; k += step) {
    angle = angle + phi[k];  // theta + sum_{j = h(i)}^{k} phi_j
    const double f = (k == i) ? 1.0 : 2.0;
    px = px + sg * d * f * cos(angle);
    py = py + sg * d * f * sin(angle);
    if (k == i) break;
  }
  *xi = px;
  *yi = py;
  *thi = angle;
}

}  // namespace anguilla::model::testing
