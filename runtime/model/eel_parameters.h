#pragma once
/// \file
/// Physical parameters of a planar eel: a serial chain of identical rigid links.
///
/// Frames and indices used throughout runtime/model:
/// - Links are numbered 0..n-1 from the head end; the *body link* b (default the middle
///   one, b = n/2) carries the body frame: origin at its centre, x axis along the link,
///   pointing from the head towards the tail (the paper's formula puts links 1, 2 at
///   negative x). A travelling wave that runs head -> tail therefore swims the eel
///   towards -x of the body frame.
/// - Joint j is named after the *outer* link it moves: for link i != b the joint angle is the
///   orientation of link i relative to its neighbour on the body-link side. With n = 5 and
///   b = 2 these are the paper's (phi1, phi2, phi4, phi5), in that order.
/// - Relative angles along the chain, psi_k = theta_{k+1} - theta_k (k = 1..n-1, 1-based
///   links), relate to the paper's angles by psi = (-phi1, -phi2, +phi4, +phi5): head-side
///   angles have the opposite sign. `joint_angles_from_relative` converts.
///
/// Defaults are REEL II's nondimensional values (Cortés et al., section 5).

#include <string>

namespace anguilla::model {

/// Largest chain the fixed-capacity containers hold (state vectors never allocate).
inline constexpr int kMaxLinks = 12;

/// Drag law applied at each link centre, split parallel/perpendicular to the link.
enum class DragLaw {
  kLinear,     ///< F = -mu v (the paper's viscous approximation used for planning)
  kQuadratic,  ///< F = -mu sgn(v) v^2 (the paper's eq. 1)
};

const char* to_string(DragLaw law);
/// Parses "linear" or "quadratic"; throws std::invalid_argument naming the value otherwise.
DragLaw drag_law_from_string(const std::string& name);

struct EelParameters {
  int n_links = 5;           ///< number of links, n >= 3
  int body_link = -1;        ///< index of the body link; -1 means the middle one, n / 2
  double half_length = 1.0;  ///< d: each link is 2d long
  double mass = 1.0;         ///< m, per link
  double inertia = 0.37;     ///< J, per link, about its centre
  double mu_perp = 18.0;     ///< drag coefficient perpendicular to a link
  double mu_par = 1.8;       ///< drag coefficient along a link
  DragLaw drag = DragLaw::kLinear;

  /// The body link index with -1 resolved.
  int body() const { return body_link < 0 ? n_links / 2 : body_link; }
  /// Number of joints s = n - 1.
  int shape_dim() const { return n_links - 1; }
  /// Dimension of z = (x, y, theta, p_x, p_y, p_theta, r_1..r_s).
  int state_dim() const { return 6 + shape_dim(); }
  /// Throws model::FieldError (field_error.h) naming the offending field and value: n_links
  /// in 3..kMaxLinks, body_link -1 or a link index, half_length, mass, inertia in
  /// [kMinBodyScale, kMaxBodyScale], mu_perp, mu_par in [0, kMaxDrag].
  void validate() const;

  /// Every field equal (the nominal table applies to the model it was solved for).
  bool operator==(const EelParameters&) const = default;
};

/// Ranges of the nondimensional body parameters (REEL II: d = m = 1, J = 0.37). Beyond them
/// the arithmetic of the model degrades (the locked inertia's Schur complement, overflow of
/// the drag terms) long before a physical eel would.
inline constexpr double kMinBodyScale = 1e-3;
inline constexpr double kMaxBodyScale = 1e3;
/// Largest drag coefficient. The drag makes the momentum equation stiff: its fastest
/// eigenvalue grows about like mu / m (REEL II, mu_perp = 18: RK4 is stable up to a step of
/// ~0.16), so mu_perp = 1000 needs ~60x more RK4 steps than the default.
inline constexpr double kMaxDrag = 1e3;

/// Layout of the state z = (g, p, r): g = (x, y, theta) pose of the body link in the world,
/// p = dl/dxi the whole chain's momentum in the body frame about the body link's centre,
/// r the joint angles.
namespace state_index {
inline constexpr int kX = 0;
inline constexpr int kY = 1;
inline constexpr int kTheta = 2;
inline constexpr int kP = 3;  ///< p_x, p_y, p_theta at 3, 4, 5
inline constexpr int kR = 6;  ///< joint angles from 6 on
}  // namespace state_index

}  // namespace anguilla::model
