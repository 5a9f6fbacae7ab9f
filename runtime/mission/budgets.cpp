#include "runtime/mission/budgets.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include <fmt/format.h>

namespace anguilla::mission {

void Budgets::validate() const {
  auto positive = [](const char* name, double value) {
    if (!std::isfinite(value) || value <= 0.0) {
      throw std::invalid_argument(
          fmt::format("budgets.{} must be a finite number > 0 (got {})", name, value));
    }
  };
  positive("instructions", static_cast<double>(instructions));
  positive("wall_s", wall_s);
  positive("pattern_steps", pattern_steps);
  positive("abort_instructions", static_cast<double>(abort_instructions));
  positive("abort_wall_s", abort_wall_s);
  positive("abort_memory_bytes", static_cast<double>(abort_memory_bytes));
  if (memory_bytes < (std::size_t{256} << 10)) {
    throw std::invalid_argument(
        fmt::format("budgets.memory_bytes must be at least 256 KiB (got {} bytes)", memory_bytes));
  }
}

void* MemoryBudget::allocate(void* ud, void* ptr, std::size_t old_size, std::size_t new_size) {
  auto* self = static_cast<MemoryBudget*>(ud);
  // For a new block (ptr == nullptr) Lua passes the object's type in old_size, not a size.
  const std::size_t old_bytes = ptr != nullptr ? old_size : 0;
  if (new_size == 0) {
    std::free(ptr);
    self->used_ -= old_bytes;
    return nullptr;
  }
  if (new_size > old_bytes &&
      new_size - old_bytes > self->cap_ - std::min(self->used_, self->cap_)) {
    if (!self->refused_ && self->refusal_hook_ != nullptr) self->refusal_hook_(self->refusal_data_);
    self->refused_ = true;
    self->refused_request_ = new_size;
    return nullptr;  // Lua raises "not enough memory"; the engine aborts the mission
  }
  void* block = std::realloc(ptr, new_size);
  if (block == nullptr) {
    self->refused_ = true;
    self->refused_request_ = new_size;
    return nullptr;
  }
  self->used_ = self->used_ - old_bytes + new_size;
  if (self->used_ > self->peak_) self->peak_ = self->used_;
  return block;
}

void BudgetMeter::begin(std::uint64_t instructions, double wall_s, std::string what,
                        std::string prefix) {
  instruction_limit_ = instructions;
  wall_limit_s_ = wall_s;
  what_ = std::move(what);
  prefix_ = std::move(prefix);
  used_instructions_ = 0;
  start_ = std::chrono::steady_clock::now();
}

double BudgetMeter::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::optional<std::string> BudgetMeter::exceeded() const {
  if (used_instructions_ > instruction_limit_) {
    return fmt::format(
        "instruction budget exceeded: more than {} Lua instructions {} "
        "(budgets.{}instructions)",
        instruction_limit_, what_, prefix_);
  }
  const double elapsed = elapsed_s();
  if (elapsed > wall_limit_s_) {
    return fmt::format(
        "wall-clock budget exceeded: {:.2f} s of Lua time {} (limit {} s, "
        "budgets.{}wall_s)",
        elapsed, what_, wall_limit_s_, prefix_);
  }
  return std::nullopt;
}

std::string format_bytes(std::size_t bytes) {
  if (bytes >= (std::size_t{1} << 20) && bytes % (std::size_t{1} << 20) == 0) {
    return fmt::format("{} MiB", bytes >> 20);
  }
  if (bytes >= (std::size_t{1} << 10) && bytes % (std::size_t{1} << 10) == 0) {
    return fmt::format("{} KiB", bytes >> 10);
  }
  if (bytes >= (std::size_t{1} << 20)) return fmt::format("{:.1f} MiB", bytes / 1048576.0);
  if (bytes >= (std::size_t{1} << 10)) return fmt::format("{:.1f} KiB", bytes / 1024.0);
  return fmt::format("{} B", bytes);
}

}  // namespace anguilla::mission
