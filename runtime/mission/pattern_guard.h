#pragma once
/// \file
/// Bounds Lua pattern matching before it starts. string.find/match/gmatch/gsub run in C and
/// never reach the engine's count hook, and Lua's backtracking matcher takes time polynomial
/// in the subject length with the number of repetitions as the exponent:
/// string.rep("a", 5e4):find(".-.-.-.-b") would run for centuries. The sandbox replaces the
/// four functions by wrappers that compute a worst-case step bound from the pattern's
/// structure and the subject's length and refuse the call (a Lua error) above
/// Budgets::pattern_steps. The memory cap bounds the subject length.
///
/// The bound, for a subject of n bytes and a pattern of m bytes with q repetitions
/// (`*`, `+`, `-` after a single-character class), o optional items (`?`), k back-references
/// (`%1`..`%9`) and b balances (`%bxy`):
///   steps <= S (n + 1)^(q + k + b) 2^o (2 m + 1),  S = 1 if anchored (^, not for gmatch)
///                                                   else n + 1
/// where a step is one call of the matcher or one single-character test (each repetition
/// tries at most n + 1 lengths, each `?` two choices, each back-reference and balance scans
/// at most n bytes; by induction over the pattern's items). A plain find (plain = true, or
/// no special characters) costs at most (n + 1) m. tests/unit/mission/pattern_guard_test.cpp
/// checks the bound against a reference matcher's count.
///
/// Example:
///   PatternShape s = analyse_pattern("^(%w+)=(%w+)$");  // 2 repetitions, anchored
///   double steps = worst_case_steps(s, 100, PatternCall::kFind);  // 101^2 * 29

#include <cstddef>
#include <string_view>

struct lua_State;

namespace anguilla::mission {

struct PatternShape {
  bool anchored = false;    ///< starts with '^'
  bool specials = false;    ///< any of ^$*+?.([%- (else a find is a plain search)
  int repetitions = 0;      ///< '*', '+', '-' after a single-character class
  int optionals = 0;        ///< '?' after a single-character class
  int back_references = 0;  ///< %1..%9
  int balances = 0;         ///< %bxy
  std::size_t length = 0;   ///< pattern bytes
};

enum class PatternCall { kFind, kFindPlain, kMatch, kGmatch, kGsub };

/// The structure of a Lua pattern (never fails: a malformed pattern is counted as far as it
/// goes; the real matcher then reports the error).
PatternShape analyse_pattern(std::string_view pattern);

/// The worst-case matcher steps of one call on a subject of `subject_bytes`.
double worst_case_steps(const PatternShape& shape, std::size_t subject_bytes, PatternCall call);

/// Replaces find, match, gmatch and gsub in the table at stack index `string_table` by
/// guarded wrappers refusing calls whose bound exceeds `max_steps`. Raises on memory errors
/// (call in protected mode).
void guard_pattern_functions(lua_State* L, int string_table, double max_steps);

}  // namespace anguilla::mission
