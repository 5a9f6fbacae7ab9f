#pragma once
/// \file
/// The `--do` step syntax of `anguilla run`:
///   forward:D[:N]     D metres towards the head (negative: tail first), N periods
///   turn:A[:N]        A radians counter-clockwise, or "90deg" for degrees (|A| <= pi)
///   parallel:D[:N]    D metres to +y of the middle link's frame (the eel's right)
///   hold:S            joints held S seconds ("2s" or "2")
///   stop              straighten and hold
/// N may be written "4" or "4periods". Parsing is strict: numbers are plain decimal
/// ("1.5", "-2e-1"); blanks, hex, trailing characters, NaN, infinity and values out of range
/// are errors naming the step text.

#include <string>

#include "runtime/control/step.h"

namespace anguilla::app {

/// Throws std::invalid_argument naming the text and what is wrong.
control::StepRequest parse_step(const std::string& text);

}  // namespace anguilla::app
