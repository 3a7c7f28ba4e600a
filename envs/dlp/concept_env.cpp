#include "pqrl/envs/dlp/concept_env.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace pqrl::envs {

dlp::Concept make_concept(const std::string& who, dlp::Group group, dlp::BigInt g, dlp::BigInt s) {
  if (g < 1 || g >= group.p() || !group.is_generator(g)) {
    throw std::domain_error(fmt::format("{}: g = {} is not a generator of Z_p^* (p = {})", who,
                                        dlp::to_string(g), dlp::to_string(group.p())));
  }
  if (s < 0 || s > group.p() - 2) {
    throw std::invalid_argument(fmt::format("{}: secret s = {} outside [0, p-2] (p = {})", who,
                                            dlp::to_string(s), dlp::to_string(group.p())));
  }
  return dlp::Concept(std::move(group), std::move(g), std::move(s));
}

void check_unit_interval(const std::string& who, const char* what, double value) {
  if (!(value >= 0.0 && value <= 1.0)) {
    throw std::invalid_argument(fmt::format("{}: {} {} outside [0, 1]", who, what, value));
  }
}

std::optional<dlp::BigInt> ConceptEnv::recorded_log(const dlp::BigInt& x) const {
  if (auto it = record_.find(x); it != record_.end()) return it->second;
  return std::nullopt;
}

dlp::LabelledPoint ConceptEnv::draw_point(Rng& rng) {
  dlp::LabelledSample sample = dlp::sample_labelled_point(concept_, rng);
  record(sample.point.x, sample.log.y);
  return std::move(sample.point);
}

}  // namespace pqrl::envs
