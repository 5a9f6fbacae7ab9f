#include "runtime/model/units.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace anguilla::model {

void Units::validate() const {
  auto positive = [](const char* field, double v) {
    if (!std::isfinite(v) || v <= 0.0)
      throw std::invalid_argument(fmt::format("units: {} = {:g} must be finite and > 0", field, v));
  };
  positive("metres_per_unit", metres_per_unit);
  positive("seconds_per_unit", seconds_per_unit);
  positive("kilograms_per_unit", kilograms_per_unit);
}

}  // namespace anguilla::model
