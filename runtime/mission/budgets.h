#pragma once
/// \file
/// What a mission's Lua code may consume, and the two meters that enforce it: a memory cap
/// (MemoryBudget, the lua_Alloc of the mission's state) and an instruction / wall-clock meter
/// (BudgetMeter, read by the engine's count hook every kHookInterval VM instructions).
///
/// The instruction and wall-clock budgets are per *slice*: the Lua time between two motion
/// calls (a slice starts when the engine resumes the mission and ends when it yields in a
/// motion). Waiting for a motion costs nothing. The memory cap is a hard ceiling on the Lua
/// heap, garbage included; an allocation that would cross it is refused and the mission is
/// aborted, even if a pcall catches the "not enough memory" error.
///
/// Library functions running in C never reach the count hook. They are bounded instead: every
/// C library call the sandbox offers is linear (or n log n for table.sort) in sizes the memory
/// cap limits, except pattern matching, whose worst case the sandbox bounds before the match
/// starts (pattern_guard.h, `pattern_steps`). The wall clock is checked at the next hook.
///
/// Example:
///   Budgets b;                  // the defaults below
///   b.instructions = 1'000'000; // a tighter mission
///   b.validate();               // throws std::invalid_argument naming the field

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace anguilla::mission {

/// The count hook runs every kHookInterval Lua VM instructions; budgets are enforced to
/// within this granularity.
inline constexpr int kHookInterval = 1000;

struct Budgets {
  /// Lua VM instructions per slice (between two motion calls). ~0.2-0.5 s of CPU.
  std::uint64_t instructions = 50'000'000;
  /// Wall time per slice [s], C library time included.
  double wall_s = 5.0;
  /// Lua heap cap [bytes], garbage included.
  std::size_t memory_bytes = std::size_t{64} << 20;
  /// Worst-case matcher steps of one string.find/match/gmatch/gsub call (pattern_guard.h);
  /// 1e8 steps are well under a second.
  double pattern_steps = 1e8;
  /// All on_abort handlers together: instructions, wall time [s] and the heap [bytes] they may
  /// add on top of what the mission holds when the abort starts.
  std::uint64_t abort_instructions = 10'000'000;
  double abort_wall_s = 2.0;
  std::size_t abort_memory_bytes = std::size_t{8} << 20;

  /// Throws std::invalid_argument naming the field and value if a budget is zero, negative
  /// or not finite, or the memory cap is under 256 KiB (the sandbox itself needs ~100 KiB).
  void validate() const;
};

/// The memory cap of one lua_State: pass `MemoryBudget::allocate` and the object to
/// lua_newstate. Used only by the thread that runs the state.
///
/// Example:
///   MemoryBudget memory(64 << 20);
///   lua_State* L = lua_newstate(&MemoryBudget::allocate, &memory);
class MemoryBudget {
 public:
  explicit MemoryBudget(std::size_t cap_bytes) : cap_(cap_bytes) {}

  /// The lua_Alloc: refuses (returns nullptr) any growth that would take the heap over the
  /// cap, and remembers it (refused()).
  static void* allocate(void* ud, void* ptr, std::size_t old_size, std::size_t new_size);

  std::size_t used() const { return used_; }
  std::size_t peak() const { return peak_; }
  std::size_t cap() const { return cap_; }
  void set_cap(std::size_t cap_bytes) { cap_ = cap_bytes; }
  /// True once an allocation was refused since the last clear_refusal().
  bool refused() const { return refused_; }
  std::size_t refused_request() const { return refused_request_; }
  void clear_refusal() { refused_ = false; }
  /// Called (once per refusal, on the allocating thread) when an allocation is refused, e.g.
  /// to note where the mission was. It must not allocate Lua memory.
  void set_refusal_hook(void (*hook)(void*), void* data) {
    refusal_hook_ = hook;
    refusal_data_ = data;
  }

 private:
  std::size_t cap_;
  std::size_t used_ = 0;
  std::size_t peak_ = 0;
  bool refused_ = false;
  std::size_t refused_request_ = 0;
  void (*refusal_hook_)(void*) = nullptr;
  void* refusal_data_ = nullptr;
};

/// Instruction and wall-clock accounting of the current slice.
///
/// Example:
///   BudgetMeter meter;
///   meter.begin(budgets.instructions, budgets.wall_s, "since the last motion call");
///   meter.add_instructions(kHookInterval);                 // from the count hook
///   if (auto why = meter.exceeded()) abort_mission(*why);
class BudgetMeter {
 public:  /// Starts a slice; `what` completes the messages ("since the last motion call") and
  /// `prefix` names the budgets' fields ("" for budgets.instructions / wall_s, "abort_" for
  /// budgets.abort_instructions / abort_wall_s).
  void begin(std::uint64_t instructions, double wall_s, std::string what, std::string prefix = "");
  void add_instructions(std::uint64_t n) { used_instructions_ += n; }
  std::uint64_t instructions() const { return used_instructions_; }
  double elapsed_s() const;
  /// A message naming the budget, its limit and what was used, if one is exceeded.
  std::optional<std::string> exceeded() const;

 private:
  std::uint64_t instruction_limit_ = 0;
  double wall_limit_s_ = 0.0;
  std::string what_;
  std::string prefix_;
  std::uint64_t used_instructions_ = 0;
  std::chrono::steady_clock::time_point start_{};
};

/// "64 MiB", "512 KiB", "953.7 MiB", "300 B": for messages.
std::string format_bytes(std::size_t bytes);

}  // namespace anguilla::mission
