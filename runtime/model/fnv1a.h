#pragma once
/// \file
/// FNV-1a, 64 bits: the one hash of names and bytes the runtime keys things by (gait cache file
/// names, the nominal table's fingerprint, a test's seed). Not for security.
///
///   std::uint64_t h = fnv1a("forward");          // from the standard offset basis
///   h = fnv1a(more_bytes, h);                      // continued over more bytes

#include <cstdint>
#include <string_view>

namespace anguilla::model {

inline constexpr std::uint64_t kFnvOffsetBasis = 14695981039346656037ull;

inline std::uint64_t fnv1a(std::string_view bytes, std::uint64_t h = kFnvOffsetBasis) {
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

}  // namespace anguilla::model
