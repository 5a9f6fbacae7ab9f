#include "runtime/model/eel_parameters.h"

#include <fmt/format.h>

#include "runtime/model/field_error.h"

namespace anguilla::model {

const char* to_string(DragLaw law) { return law == DragLaw::kLinear ? "linear" : "quadratic"; }

DragLaw drag_law_from_string(const std::string& name) {
  if (name == "linear") return DragLaw::kLinear;
  if (name == "quadratic") return DragLaw::kQuadratic;
  throw FieldError("drag",
                   fmt::format("`drag` = '{}' is not one of: linear, quadratic", abbreviate(name)));
}

void EelParameters::validate() const {
  check_range("n_links", n_links, 3, kMaxLinks);
  if (body_link != -1) check_range("body_link", body_link, 0, n_links - 1);
  check_range("half_length", half_length, kMinBodyScale, kMaxBodyScale);
  check_range("mass", mass, kMinBodyScale, kMaxBodyScale);
  check_range("inertia", inertia, kMinBodyScale, kMaxBodyScale);
  check_range("mu_perp", mu_perp, 0.0, kMaxDrag);
  check_range("mu_par", mu_par, 0.0, kMaxDrag);
}

}  // namespace anguilla::model
