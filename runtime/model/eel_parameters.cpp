#include "runtime/model/eel_parameters.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace anguilla::model {

const char* to_string(DragLaw law) { return law == DragLaw::kLinear ? "linear" : "quadratic"; }

DragLaw drag_law_from_string(const std::string& name) {
  if (name == "linear") return DragLaw::kLinear;
  if (name == "quadratic") return DragLaw::kQuadratic;
  throw std::invalid_argument(fmt::format("drag law '{}' is not one of: linear, quadratic", name));
}

void EelParameters::validate() const {
  auto fail = [](const char* field, auto value, const char* why) {
    throw std::invalid_argument(fmt::format("eel parameter {} = {}: {}", field, value, why));
  };
  if (n_links < 3) fail("n_links", n_links, "needs at least 3 links");
  if (n_links > kMaxLinks) fail("n_links", n_links, "more links than kMaxLinks = 12");
  if (body_link < -1 || body_link >= n_links)
    fail("body_link", body_link, "must be -1 (middle) or a link index 0..n_links-1");
  auto positive = [&](const char* field, double v) {
    if (!std::isfinite(v) || v <= 0.0) fail(field, v, "must be finite and > 0");
  };
  positive("half_length", half_length);
  positive("mass", mass);
  positive("inertia", inertia);
  auto nonnegative = [&](const char* field, double v) {
    if (!std::isfinite(v) || v < 0.0) fail(field, v, "must be finite and >= 0");
  };
  nonnegative("mu_perp", mu_perp);
  nonnegative("mu_par", mu_par);
}

}  // namespace anguilla::model
