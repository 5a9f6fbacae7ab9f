// The pattern guard's bound against an independent count: a reference backtracking matcher
// with Lua's semantics (literals, '.', '*', '+', '-', '?', '^') that counts its single-character
// tests. The bound must hold for every pattern and subject, and the guard must refuse a real
// bomb at once while ordinary patterns pass.
#include "runtime/mission/pattern_guard.h"

#include <random>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/mission_runs.h"

namespace anguilla::mission {
namespace {

/// Lua's matcher (lstrlib.c do_match, max_expand, min_expand) for the subset above, counting
/// single-character tests in `steps`. Returns the end of the match or -1.
struct ReferenceMatcher {
  const std::string& s;
  const std::string& p;
  double steps = 0;

  bool single(std::size_t si, std::size_t pi) {
    steps += 1;
    return si < s.size() && (p[pi] == '.' || p[pi] == s[si]);
  }
  long match(std::size_t si, std::size_t pi) {
    steps += 1;
    if (pi == p.size()) return static_cast<long>(si);
    const char q = pi + 1 < p.size() ? p[pi + 1] : '\0';
    if (q == '*' || q == '+') {
      std::size_t i = 0;
      while (single(si + i, pi)) ++i;
      const std::size_t lowest = q == '+' ? 1 : 0;
      for (long k = static_cast<long>(i); k >= static_cast<long>(lowest); --k) {
        const long r = match(si + k, pi + 2);
        if (r >= 0) return r;
      }
      return -1;
    }
    if (q == '-') {
      for (;;) {
        const long r = match(si, pi + 2);
        if (r >= 0) return r;
        if (!single(si, pi)) return -1;
        ++si;
      }
    }
    if (q == '?') {
      if (single(si, pi)) {
        const long r = match(si + 1, pi + 2);
        if (r >= 0) return r;
      }
      return match(si, pi + 2);
    }
    if (!single(si, pi)) return -1;
    return match(si + 1, pi + 1);
  }
  /// string.match: every start unless anchored.
  bool find() {
    const bool anchored = !p.empty() && p[0] == '^';
    const std::string body = anchored ? p.substr(1) : p;
    ReferenceMatcher m{s, body};
    for (std::size_t start = 0; start <= s.size(); ++start) {
      if (m.match(start, 0) >= 0) break;
      if (anchored) break;
    }
    steps = m.steps;
    return true;
  }
};

TEST(PatternGuard, AnalysesThePatternsStructure) {
  PatternShape s = analyse_pattern("^(%w+)=(%w+)$");
  EXPECT_TRUE(s.anchored);
  EXPECT_EQ(s.repetitions, 2);
  EXPECT_EQ(s.optionals, 0);
  s = analyse_pattern("[%]%-]*x?y-%1%b()%f[%w]z+");
  EXPECT_FALSE(s.anchored);
  EXPECT_EQ(s.repetitions, 3);  // [...]*, y-, z+
  EXPECT_EQ(s.optionals, 1);
  EXPECT_EQ(s.back_references, 1);
  EXPECT_EQ(s.balances, 1);
  EXPECT_FALSE(analyse_pattern("hello world").specials);
  EXPECT_TRUE(analyse_pattern("a.b").specials);
  EXPECT_EQ(analyse_pattern("%*%+%-").repetitions, 0);  // escaped, literal
}

TEST(PatternGuard, BoundHoldsAgainstAReferenceMatchersCount) {
  std::mt19937 rng(12345);
  const std::string atoms = "ab.";
  const std::string quantifiers = "*+-?";
  double worst_ratio = 0.0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::string p = rng() % 4 == 0 ? "^" : "";
    const int items = 1 + static_cast<int>(rng() % 5);
    for (int i = 0; i < items; ++i) {
      p += atoms[rng() % atoms.size()];
      if (rng() % 2 == 0) p += quantifiers[rng() % quantifiers.size()];
    }
    std::string s(rng() % 13, 'a');
    for (char& c : s) c = rng() % 5 == 0 ? 'b' : 'a';
    ReferenceMatcher m{s, p};
    m.find();
    // string.match always runs the pattern matcher (find may use a plain search instead).
    const double bound = worst_case_steps(analyse_pattern(p), s.size(), PatternCall::kMatch);
    ASSERT_LE(m.steps, bound) << "pattern " << p << " subject " << s;
    worst_ratio = std::max(worst_ratio, m.steps / bound);
  }
  EXPECT_GT(worst_ratio, 0.05);  // and the bound is not vacuous
}

TEST(PatternGuard, BoundGrowsLikeTheRealWorstCase) {
  // "a*a*a*b" on "aaaa...": the reference count grows as n^4 (3 repetitions, every start).
  const std::string p = "a*a*a*b";
  double previous = 0;
  for (std::size_t n : {16u, 32u, 64u}) {
    const std::string s(n, 'a');
    ReferenceMatcher m{s, p};
    m.find();
    const double bound = worst_case_steps(analyse_pattern(p), n, PatternCall::kFind);
    EXPECT_LE(m.steps, bound);
    EXPECT_GT(m.steps, bound / 200) << n;
    if (previous > 0) {
      EXPECT_GT(m.steps / previous, 10.0);  // tending to 2^4 per doubling
    }
    previous = m.steps;
  }
}

TEST(PatternGuard, PlainFindAndGmatchBounds) {
  const PatternShape s = analyse_pattern("^a*");
  EXPECT_EQ(worst_case_steps(s, 9, PatternCall::kFindPlain), 10.0 * 3);
  EXPECT_EQ(worst_case_steps(s, 9, PatternCall::kFind), 10.0 * 7);  // anchored: 10^1 (2*3+1)
  EXPECT_GT(worst_case_steps(s, 9, PatternCall::kGmatch),
            worst_case_steps(s, 9, PatternCall::kFind));  // gmatch ignores '^'
}

TEST(PatternGuard, RefusesABombAndLetsOrdinaryPatternsThrough) {
  testing::ScriptedBackend b;
  const testing::MissionRun run = testing::run_source(R"(
local k, v = ("speed=12"):match("^(%w+)=(%w+)$")
assert(k == "speed" and v == "12")
local n = 0
for w in ("a,b,,c"):gmatch("[^,]+") do n = n + 1 end
assert(n == 3)
assert(("x"):rep(100000):find("xy", 1, true) == nil)
local s = ("x"):gsub("x", "%0%0")
assert(s == "xx")
local t0 = os.clock()
local ok, err = pcall(string.find, string.rep("a", 50000), ".-.-.-.-.-b")
assert(not ok and err:find("over the sandbox's limit", 1, true), err)
assert(os.clock() - t0 < 5, "refused before matching")
string.rep("a", 3000):match("(.-)(.-)(.-)b")
)",
                                                      b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kFailed);
  EXPECT_EQ(run.outcome.where, "mission.lua:14");
  EXPECT_NE(run.outcome.reason.find("string.match: the pattern may take up to"), std::string::npos)
      << run.outcome.reason;
  EXPECT_NE(run.outcome.reason.find("budgets.pattern_steps"), std::string::npos);
}

}  // namespace
}  // namespace anguilla::mission
