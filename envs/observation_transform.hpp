#pragma once
/// \file
/// A real-vector view of any environment: ObservationTransform<From> wraps an
/// environment observing `From` and maps every observation through a function to an
/// Eigen vector, so that everything written for envs::Env (the REINFORCE trainer, the
/// policies) runs on it. Rewards, `terminated` and `truncated` pass unchanged. The
/// DNN agent's view of a DLP environment (the ±1 bits of x and the shown label) is
/// one: ObservationTransform<DlpObservation>.

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "pqrl/envs/env.hpp"

namespace pqrl::envs {

/// `env` seen through `transform`: an envs::Env whose observations are
/// transform(observation) and lie in `space`.
template <class From>
class ObservationTransform final : public Env {
 public:
  /// The observation map; must be a pure function (clones share a copy of it).
  using Transform = std::function<Eigen::VectorXd(const From&)>;

  /// Owns `env`; its id() is env's id, "/", then `name` (e.g. "SL-DLP-v0/bits").
  /// Throws std::invalid_argument when env or transform is null.
  ObservationTransform(std::unique_ptr<BasicEnv<From>> env, Transform transform, BoxSpace space,
                       std::string name)
      : env_(std::move(env)),
        transform_(std::move(transform)),
        space_(std::move(space)),
        name_(std::move(name)) {
    if (!env_) throw std::invalid_argument("observation transform: null environment");
    if (!transform_) throw std::invalid_argument("observation transform: null transform");
  }

  std::string id() const override { return env_->id() + "/" + name_; }
  int num_actions() const override { return env_->num_actions(); }
  Eigen::VectorXd reset(std::uint64_t seed) override { return transform_(env_->reset(seed)); }
  Eigen::VectorXd reset() override { return transform_(env_->reset()); }
  StepResult step(int action) override {
    Step<From> inner = env_->step(action);
    return {transform_(inner.observation), inner.reward, inner.terminated, inner.truncated};
  }
  BoxSpace observation_space() const override { return space_; }
  std::unique_ptr<Env> clone() const override {
    return std::make_unique<ObservationTransform>(env_->clone(), transform_, space_, name_);
  }

  /// The wrapped environment.
  const BasicEnv<From>& inner() const { return *env_; }

 private:
  std::unique_ptr<BasicEnv<From>> env_;
  Transform transform_;
  BoxSpace space_;
  std::string name_;
};

}  // namespace pqrl::envs
