#include "pqrl/dlp/concept.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <utility>

#include "pqrl/dlp/dlog.hpp"

namespace pqrl::dlp {

namespace {

Group checked_group(Group group) {
  if (group.p() < 3) {
    throw std::domain_error(
        fmt::format("concept: p = {} must be an odd prime", to_string(group.p())));
  }
  return group;
}

}  // namespace

Concept::Concept(Group group, BigInt g, BigInt s)
    : group_(checked_group(std::move(group))), g_(std::move(g)), s_(std::move(s)) {
  if (!group_.is_generator(g_)) {  // also rejects g ∉ [1, p−1]
    throw std::domain_error(fmt::format("concept: g = {} does not generate Z_p^* for p = {}",
                                        to_string(g_), to_string(group_.p())));
  }
  if (s_ < 0 || s_ > group_.p() - 2) {
    throw std::out_of_range(fmt::format("concept: s = {} outside [0, p-2] (p = {})", to_string(s_),
                                        to_string(group_.p())));
  }
  half_minus_one_ = (group_.p() - 3) / 2;
}

int Concept::label_of_log(const BigInt& y) const {
  const BigInt offset = (y - s_) % group_.order();  // NTL's % is in [0, p−1)
  return offset <= half_minus_one_ ? +1 : -1;
}

int Concept::label(const BigInt& x) const {
  group_.check_element(x, "concept", "x");
  return label_of_log(dlog(group_, g_, x));
}

LabelledSample sample_labelled_point(const Concept& target, Rng& rng) {
  BigInt y = random_below(rng, target.group().order());
  BigInt x = target.group().pow(target.g(), y);
  const int label = target.label_of_log(y);
  return {{std::move(x), label}, {std::move(y)}};
}

}  // namespace pqrl::dlp
