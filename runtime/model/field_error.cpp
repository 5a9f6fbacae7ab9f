#include "runtime/model/field_error.h"

#include <utility>

namespace anguilla::model {

namespace {

// Replaces every `name` in `marked` by names(name).
template <typename Name>
std::string substitute(const std::string& marked, Name&& names) {
  std::string out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t open = marked.find('`', pos);
    const std::size_t close = open == std::string::npos ? open : marked.find('`', open + 1);
    if (close == std::string::npos) {
      out += marked.substr(pos);
      return out;
    }
    out += marked.substr(pos, open - pos);
    out += names(std::string_view(marked).substr(open + 1, close - open - 1));
    pos = close + 1;
  }
}

std::string plain(const std::string& marked) {
  return substitute(marked, [](std::string_view name) { return std::string(name); });
}

}  // namespace

FieldError::FieldError(std::string field, std::string message, std::string prefix)
    : std::invalid_argument(prefix + plain(message)),
      field_(std::move(field)),
      marked_(std::move(message)),
      prefix_(std::move(prefix)) {}

std::string FieldError::render(const std::map<std::string, std::string, std::less<>>& names) const {
  return prefix_ + substitute(marked_, [&](std::string_view name) {
           const auto it = names.find(name);
           return it == names.end() ? std::string(name) : it->second;
         });
}

FieldError FieldError::prefixed(std::string_view prefix) const {
  return FieldError(field_, marked_, std::string(prefix) + prefix_);
}

std::string compact(double value) { return fmt::format("{:g}", value); }

std::string abbreviate(std::string_view text, std::size_t max) {
  if (text.size() <= max) return std::string(text);
  return fmt::format("{}... ({} characters)", text.substr(0, max), text.size());
}

}  // namespace anguilla::model
