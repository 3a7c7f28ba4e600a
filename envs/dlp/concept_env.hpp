#pragma once
/// \file
/// The part every DLP environment shares: a concept f_s over (p, g), validated
/// with messages that name the bad value, and the record of the logs the
/// environment drew (read only through envs::SimulationOracleAccess).

#include <cstddef>
#include <map>
#include <optional>
#include <string>

#include "pqrl/dlp/bigint.hpp"
#include "pqrl/dlp/concept.hpp"
#include "pqrl/dlp/group.hpp"
#include "pqrl/envs/dlp/dlp_env.hpp"

namespace pqrl::envs {

/// Builds the concept f_s over Z_p^* for an environment named `who`. Throws
/// std::domain_error when g ∉ [1, p−1] or does not generate Z_p^*, and
/// std::invalid_argument when s ∉ [0, p−2]; messages name `who` and the value.
/// (A non-prime p is rejected earlier, by dlp::Group, with std::domain_error.)
dlp::Concept make_concept(const std::string& who, dlp::Group group, dlp::BigInt g, dlp::BigInt s);

/// Throws std::invalid_argument "`who`: `what` v outside [0, 1]" unless v ∈ [0, 1].
void check_unit_interval(const std::string& who, const char* what, double value);

/// A DLP environment over a concept, with a record of the logs it knows.
class ConceptEnv : public DlpEnv {
 public:
  const dlp::BigInt& p() const override { return concept_.group().p(); }
  const dlp::BigInt& g() const override { return concept_.g(); }
  /// Number of states whose log the environment has recorded (memory: one entry each).
  std::size_t recorded_count() const { return record_.size(); }

 protected:
  explicit ConceptEnv(dlp::Concept target) : concept_(std::move(target)) {}

  std::optional<dlp::BigInt> recorded_log(const dlp::BigInt& x) const override;
  /// Draws a labelled point through the sampler (log known) and records its log.
  dlp::LabelledPoint draw_point(Rng& rng);
  /// Records log_g(x) = y.
  void record(const dlp::BigInt& x, const dlp::BigInt& y) { record_[x] = y; }

  dlp::Concept concept_;

 private:
  std::map<dlp::BigInt, dlp::BigInt> record_;
};

}  // namespace pqrl::envs
