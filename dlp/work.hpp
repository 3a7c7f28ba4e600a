#pragma once
/// \file
/// The one unit of work every discrete-log solver reports and is budgeted in: the
/// group operation (one multiplication mod p; a k-bit exponentiation counts 2k).
/// Index calculus converts its sieve, linear-algebra and descent work into this
/// unit at measured rates (dlp/README.md), so a budget means the same amount of
/// work whichever method runs. Internal (namespace detail).

#include <cstdint>
#include <limits>

namespace pqrl::dlp::detail {

/// Thrown by WorkMeter::spend when the budget is spent; caught at the API boundary.
struct BudgetExhausted {};

/// Counts work against a limit (unlimited by default).
class WorkMeter {
 public:
  /// A meter that throws BudgetExhausted once more than `limit` units are spent.
  explicit WorkMeter(std::uint64_t limit = std::numeric_limits<std::uint64_t>::max())
      : limit_(limit) {}
  /// Adds `units` (saturating) and throws BudgetExhausted past the limit.
  void spend(std::uint64_t units) {
    used_ = units > std::numeric_limits<std::uint64_t>::max() - used_
                ? std::numeric_limits<std::uint64_t>::max()
                : used_ + units;
    if (used_ > limit_) throw BudgetExhausted{};
  }
  /// Units left before the limit.
  std::uint64_t remaining() const { return used_ >= limit_ ? 0 : limit_ - used_; }
  /// Units spent so far.
  std::uint64_t used() const { return used_; }

 private:
  std::uint64_t limit_;
  std::uint64_t used_ = 0;
};

}  // namespace pqrl::dlp::detail
