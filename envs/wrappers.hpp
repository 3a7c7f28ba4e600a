#pragma once
/// \file
/// Generic wrappers of the environment contract (envs/basic_env.hpp), for any
/// observation type: BasicTimeLimit (ends episodes after max_steps by setting
/// `truncated`) and BasicStepBudget (caps the total steps over all episodes; the step
/// attempted without budget ends the episode with `truncated`, never `terminated`).
/// envs::TimeLimit and envs::StepBudget (env.hpp) and envs::DlpTimeLimit and
/// envs::DlpStepBudget (dlp/dlp_env.hpp) are their instances; the observation
/// transform (real-vector views of any environment) is in observation_transform.hpp.
///
/// A wrapper forwards what the wrapped environment states (ForwardingEnv<Obs>,
/// specialised beside each observation type), never the DLP log record: an oracle
/// attached to a wrapper finds nothing. A wrapper owns what it wraps, or borrows it
/// (BasicStepBudget only, for a caller that keeps using the environment); clone()
/// always copies the wrapped environment, so the copy is independent.
///
/// Include envs/env.hpp or envs/dlp/dlp_env.hpp, not this header alone.

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "pqrl/envs/basic_env.hpp"

namespace pqrl::envs {

/// The part of every wrapper that does not depend on the observation type: the
/// wrapped environment, its id and actions, and resets that tell the wrapper an
/// episode started (on_start).
template <class Obs>
class WrapperBase : public BasicEnv<Obs> {
 public:
  std::string id() const override { return env_->id(); }
  int num_actions() const override { return env_->num_actions(); }
  Obs reset(std::uint64_t seed) override {
    Obs first = env_->reset(seed);
    on_start(first);
    return first;
  }
  Obs reset() override {
    Obs first = env_->reset();
    on_start(first);
    return first;
  }
  /// The wrapped environment.
  const BasicEnv<Obs>& inner() const { return *env_; }

 protected:
  /// Owns `env`; throws std::invalid_argument "`who`: null environment" when it is null.
  WrapperBase(std::unique_ptr<BasicEnv<Obs>> env, const char* who)
      : owned_(std::move(env)), env_(owned_.get()) {
    if (!env_) throw std::invalid_argument(std::string(who) + ": null environment");
  }
  /// Borrows `env`, which must outlive this wrapper (clones own a copy).
  explicit WrapperBase(BasicEnv<Obs>& env) : env_(&env) {}

  /// The wrapped environment, to step it.
  BasicEnv<Obs>& wrapped() { return *env_; }
  /// Called with the first observation of every episode started through the wrapper.
  virtual void on_start(const Obs& first) { (void)first; }

 private:
  std::unique_ptr<BasicEnv<Obs>> owned_;
  BasicEnv<Obs>* env_;
};

/// A wrapper forwarding the wrapped environment's EnvProperties<Obs>; specialised
/// beside each observation type (the primary template is never defined).
template <class Obs>
class ForwardingEnv;

/// Ends episodes after `max_steps` steps by setting `truncated` (on the step whose
/// count reaches the limit; `terminated` may be true on the same step), as
/// Gymnasium's TimeLimit does. Stepping an ended episode throws std::logic_error.
template <class Obs>
class BasicTimeLimit final : public ForwardingEnv<Obs> {
 public:
  /// Throws std::invalid_argument when env is null or max_steps < 1.
  BasicTimeLimit(std::unique_ptr<BasicEnv<Obs>> env, int max_steps)
      : ForwardingEnv<Obs>(std::move(env), "time limit"), max_steps_(max_steps) {
    if (max_steps < 1) {
      throw std::invalid_argument("time limit: max_steps " + std::to_string(max_steps) +
                                  " must be at least 1");
    }
  }

  Step<Obs> step(int action) override {
    if (done_) {
      throw std::logic_error("time limit: episode of " + this->id() +
                             " has ended (or was never reset); call reset()");
    }
    Step<Obs> result = this->wrapped().step(action);
    ++elapsed_;
    if (elapsed_ >= max_steps_) result.truncated = true;
    done_ = result.done();
    return result;
  }

  std::unique_ptr<BasicEnv<Obs>> clone() const override {
    auto copy = std::make_unique<BasicTimeLimit>(this->inner().clone(), max_steps_);
    copy->elapsed_ = elapsed_;
    copy->done_ = done_;
    return copy;
  }

  /// The limit.
  int max_steps() const { return max_steps_; }
  /// Steps of the current episode.
  int elapsed_steps() const { return elapsed_; }

 protected:
  void on_start(const Obs&) override {
    elapsed_ = 0;
    done_ = false;
  }

 private:
  int max_steps_;
  int elapsed_ = 0;
  bool done_ = true;
};

/// What a step budget does with a step attempted after the budget is spent.
enum class BudgetEnd {
  /// End the episode: reward 0, the last observation again, `truncated` (never
  /// `terminated`), the wrapped environment not stepped. For trainers that know no
  /// budget (the DNN agent's REINFORCE run).
  truncate,
  /// Throw std::logic_error: for callers that promised to stay within the budget.
  refuse,
};

/// Caps the steps taken through it, over all episodes, at `budget`; resets are free.
/// A clone copies the count and the wrapped environment (an independent copy with
/// the same remaining budget).
template <class Obs>
class BasicStepBudget : public ForwardingEnv<Obs> {
 public:
  /// Owns `env`. Throws std::invalid_argument when env is null.
  BasicStepBudget(std::unique_ptr<BasicEnv<Obs>> env, std::uint64_t budget,
                  BudgetEnd end = BudgetEnd::truncate)
      : ForwardingEnv<Obs>(std::move(env), "step budget"), budget_(budget), end_(end) {}
  /// Borrows `env`, which must outlive this wrapper.
  BasicStepBudget(BasicEnv<Obs>& env, std::uint64_t budget, BudgetEnd end = BudgetEnd::truncate)
      : ForwardingEnv<Obs>(env), budget_(budget), end_(end) {}

  /// Forwards the step while budget is left; after that see BudgetEnd. Stepping an
  /// episode the budget ended, or one never started, throws std::logic_error.
  Step<Obs> step(int action) override {
    if (steps_ >= budget_) {
      if (end_ == BudgetEnd::refuse) {
        throw std::logic_error("step budget: interaction budget of " + std::to_string(budget_) +
                               " steps exhausted");
      }
      if (!started_ || cut_) {
        throw std::logic_error("step budget: the episode of " + this->id() +
                               " has ended (or was never reset); call reset()");
      }
      cut_ = true;
      Step<Obs> result;
      result.observation = last_;
      result.truncated = true;
      return result;
    }
    ++steps_;
    Step<Obs> result = this->wrapped().step(action);
    last_ = result.observation;
    return result;
  }

  std::unique_ptr<BasicEnv<Obs>> clone() const override {
    auto copy = std::make_unique<BasicStepBudget>(this->inner().clone(), budget_, end_);
    copy->steps_ = steps_;
    copy->last_ = last_;
    copy->started_ = started_;
    copy->cut_ = cut_;
    return copy;
  }

  /// Steps taken so far.
  std::uint64_t steps() const { return steps_; }
  /// Steps still allowed.
  std::uint64_t remaining() const { return budget_ - steps_; }
  /// The cap.
  std::uint64_t budget() const { return budget_; }

 protected:
  void on_start(const Obs& first) override {
    last_ = first;
    started_ = true;
    cut_ = false;
  }

 private:
  std::uint64_t budget_;
  BudgetEnd end_;
  std::uint64_t steps_ = 0;
  Obs last_{};
  bool started_ = false;
  bool cut_ = false;
};

}  // namespace pqrl::envs
