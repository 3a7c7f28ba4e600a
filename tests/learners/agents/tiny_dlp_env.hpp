#pragma once
// A test double of the three DLP environments for tiny primes (p < 2^20), written
// from the supplementary's definitions (Appendix G, Eq. 11) with brute-force logs, so
// agents and the evaluation can be checked by hand independently of envs/dlp/. It
// counts every read of its log record, for the test that classical agents never
// reach it. A clone is an independent copy of the environment but shares the read
// counter (the instrument, not the state), so an agent that trains on a copy is
// still watched.
#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "pqrl/core/random.hpp"
#include "pqrl/dlp/bigint.hpp"
#include "pqrl/envs/dlp/dlp_env.hpp"

namespace pqrl::testing {

enum class TinyKind { sl, cliffwalk, deterministic };

struct TinyConfig {
  TinyKind kind = TinyKind::sl;
  std::uint64_t p = 23;
  std::uint64_t g = 5;
  std::uint64_t s = 3;
  double gamma = 0.9;
  double delta = 0.9;  // Cliffwalk slip probability
  int horizon = 1;     // SL episode length
  int chain = 8;       // Deterministic-DLP training states k
  std::uint64_t instance_seed = 1;
};

class TinyDlpEnv final : public envs::DlpEnv {
 public:
  explicit TinyDlpEnv(TinyConfig config)
      : c_(config), p_(dlp::from_u64(config.p)), g_(dlp::from_u64(config.g)), rng_(0) {
    log_.assign(c_.p, 0);
    pow_.assign(c_.p - 1, 0);
    std::uint64_t x = 1;
    for (std::uint64_t y = 0; y + 1 < c_.p; ++y) {
      pow_[y] = x;
      log_[x] = y;
      x = x * c_.g % c_.p;
    }
    if (x != 1) throw std::invalid_argument("TinyDlpEnv: g does not return to 1");
    for (std::uint64_t y = 1; y + 1 < c_.p; ++y) {
      if (pow_[y] == 1) throw std::invalid_argument("TinyDlpEnv: g is not a generator");
    }
    if (c_.kind == TinyKind::deterministic) {
      Rng rng(c_.instance_seed);
      for (int j = 0; j <= c_.chain; ++j) chain_.push_back(pow_[uniform_below(rng, c_.p - 1)]);
    }
  }

  std::string id() const override {
    switch (c_.kind) {
      case TinyKind::sl:
        return "SL-DLP";
      case TinyKind::cliffwalk:
        return "Cliffwalk-DLP";
      case TinyKind::deterministic:
        return "Deterministic-DLP";
    }
    return "";
  }
  envs::DlpKind kind() const override {
    switch (c_.kind) {
      case TinyKind::sl:
        return envs::DlpKind::sl;
      case TinyKind::cliffwalk:
        return envs::DlpKind::cliffwalk;
      case TinyKind::deterministic:
        return envs::DlpKind::deterministic;
    }
    return envs::DlpKind::sl;
  }
  std::unique_ptr<envs::DlpEnv> clone() const override {
    return std::make_unique<TinyDlpEnv>(*this);
  }
  const dlp::BigInt& p() const override { return p_; }
  const dlp::BigInt& g() const override { return g_; }
  double gamma() const override { return c_.gamma; }

  /// f_s(x) from the brute-force log table.
  int label(std::uint64_t x) const {
    const std::uint64_t order = c_.p - 1;
    const std::uint64_t offset = (log_[x] + order - c_.s % order) % order;
    return offset <= (c_.p - 3) / 2 ? +1 : -1;
  }
  std::uint64_t log_of(std::uint64_t x) const { return log_[x]; }
  std::uint64_t log_reads() const { return *log_reads_; }
  const std::vector<std::uint64_t>& chain() const { return chain_; }

  envs::DlpObservation reset(std::uint64_t seed) override {
    rng_ = Rng(seed);
    return reset();
  }
  envs::DlpObservation reset() override {
    t_ = 0;
    active_ = true;
    switch (c_.kind) {
      case TinyKind::sl:
        state_ = draw();
        break;
      case TinyKind::cliffwalk:
        state_ = draw();
        break;
      case TinyKind::deterministic:
        if (position_ != limbo) position_ = 0;  // memory across episodes: limbo stays limbo
        break;
    }
    return observe();
  }

  envs::DlpStepResult step(int action) override {
    if (!active_) throw std::logic_error("TinyDlpEnv: no active episode");
    const int chosen = envs::label_of_action(action);
    envs::DlpStepResult r;
    ++t_;
    switch (c_.kind) {
      case TinyKind::sl:
        r.reward = chosen == label(state_) ? 1.0 : -1.0;
        state_ = draw();
        r.terminated = t_ >= c_.horizon;
        break;
      case TinyKind::cliffwalk:
        if (chosen != label(state_)) {
          r.reward = -1.0;
          r.terminated = true;
        } else if (bernoulli(rng_, c_.delta)) {
          state_ = draw();
        } else {
          state_ = state_ == c_.p - 1 ? 1 : state_ + 1;
          emitted_.insert(state_);
        }
        break;
      case TinyKind::deterministic:
        if (position_ == limbo) {
        } else if (position_ < c_.chain) {
          ++position_;
        } else {
          const bool right = chosen == label(chain_[static_cast<std::size_t>(c_.chain)]);
          r.reward = right ? 1.0 : 0.0;
          position_ = right ? 0 : limbo;
        }
        r.truncated = t_ >= c_.chain + 1;
        break;
    }
    active_ = !r.done();
    r.observation = observe();
    return r;
  }

 protected:
  std::optional<dlp::BigInt> recorded_log(const dlp::BigInt& x) const override {
    ++*log_reads_;
    if (x <= 0 || x >= p_) return std::nullopt;
    const std::uint64_t v = dlp::to_u64(x);
    if (!emitted_.count(v)) return std::nullopt;
    return dlp::from_u64(log_[v]);
  }

 private:
  static constexpr int limbo = -1;
  std::uint64_t draw() {
    const std::uint64_t x = pow_[uniform_below(rng_, c_.p - 1)];
    emitted_.insert(x);
    return x;
  }
  envs::DlpObservation observe() {
    if (c_.kind != TinyKind::deterministic) return {dlp::from_u64(state_), 0};
    if (position_ == limbo) return {dlp::BigInt(0), 0};
    const std::uint64_t x = chain_[static_cast<std::size_t>(position_)];
    emitted_.insert(x);
    return {dlp::from_u64(x), position_ < c_.chain ? label(x) : 0};
  }

  TinyConfig c_;
  dlp::BigInt p_, g_;
  Rng rng_;
  std::vector<std::uint64_t> log_, pow_, chain_;
  std::set<std::uint64_t> emitted_;
  std::shared_ptr<std::uint64_t> log_reads_ = std::make_shared<std::uint64_t>(0);
  std::uint64_t state_ = 1;
  int position_ = 0;
  int t_ = 0;
  bool active_ = false;
};

}  // namespace pqrl::testing
