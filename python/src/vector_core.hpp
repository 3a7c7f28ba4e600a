#pragma once
/// \file
/// N copies of one environment stepped together, with Gymnasium's next-step autoreset,
/// shared by the real-vector (envs.cpp) and the DLP (dlp_envs.cpp) vector environments.
///
/// Pickling: the environment interface cannot save a generator's state, so each copy keeps
/// a journal of what was done to it since its last reset(seed) (the seed, then plain resets
/// and actions); a restored vector replays the journals, which reproduces every copy's
/// generator, state, time-limit count and pending autoreset exactly.

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "common.hpp"
#include "pqrl/envs/basic_env.hpp"

namespace pqrl::python {

/// Copies of an environment with observation type `Obs` and their journals. The stepping
/// functions touch no Python object, so callers may release the GIL around them.
template <class Obs>
class VectorCore {
 public:
  /// What one vector step gives, copy by copy.
  struct Batch {
    std::vector<Obs> observations;
    std::vector<double> rewards;
    std::vector<char> terminated, truncated;
  };

  /// Takes `copies` (at least one, all of the same environment).
  explicit VectorCore(std::vector<std::unique_ptr<envs::BasicEnv<Obs>>> copies)
      : envs_(std::move(copies)), journals_(envs_.size()), needs_reset_(envs_.size(), 1) {}

  /// Number of copies.
  std::size_t size() const { return envs_.size(); }
  /// Copy `i` (for its spaces).
  const envs::BasicEnv<Obs>& env(std::size_t i) const { return *envs_[i]; }

  /// Resets every copy, copy i with seeds[i] (nullopt: it continues its own stream).
  /// Throws py::value_error when there is not one seed per copy.
  std::vector<Obs> reset(const std::vector<std::optional<std::uint64_t>>& seeds) {
    if (seeds.size() != envs_.size()) {
      throw py::value_error(
          fmt::format("reset: {} seeds for {} copies", seeds.size(), envs_.size()));
    }
    std::vector<Obs> out;
    out.reserve(envs_.size());
    for (std::size_t i = 0; i < envs_.size(); ++i) out.push_back(reset_copy(i, seeds[i]));
    return out;
  }

  /// One step of every copy. A copy whose episode ended at the previous step is reset
  /// instead (its action ignored; reward 0, terminated = truncated = false): next-step
  /// autoreset. Every action is checked before any copy moves, so a bad one changes nothing.
  /// Throws py::index_error naming the first action outside [0, num_actions).
  Batch step(const long long* actions) {
    const int n_actions = envs_.front()->num_actions();
    for (std::size_t i = 0; i < envs_.size(); ++i) {
      if (!needs_reset_[i] && (actions[i] < 0 || actions[i] >= n_actions)) {
        throw py::index_error(
            fmt::format("step: action {} of copy {} outside [0, {})", actions[i], i, n_actions));
      }
    }
    Batch b;
    b.observations.reserve(envs_.size());
    b.rewards.assign(envs_.size(), 0.0);
    b.terminated.assign(envs_.size(), 0);
    b.truncated.assign(envs_.size(), 0);
    for (std::size_t i = 0; i < envs_.size(); ++i) {
      if (needs_reset_[i]) {
        b.observations.push_back(reset_copy(i, std::nullopt));
      } else {
        b.observations.push_back(step_copy(i, static_cast<int>(actions[i]), b, i));
      }
    }
    return b;
  }

  /// [(seed or None, events), ...] per copy; events is an int32 array (4 bytes a step, so a
  /// pickle stays compact) of actions (>= 0) and -1 for a reset without seed. Needs the GIL.
  py::list journal() const {
    py::list out;
    for (const auto& j : journals_) {
      py::array_t<std::int32_t> events(static_cast<py::ssize_t>(j.events.size()));
      std::copy(j.events.begin(), j.events.end(), events.mutable_data());
      out.append(py::make_tuple(j.seed ? py::cast(*j.seed) : py::none(), events));
    }
    return out;
  }

  /// Replays journal() of a vector of the same environment and size onto this fresh one.
  /// Throws py::value_error when the number of copies differs.
  void replay(const py::list& journals) {
    if (journals.size() != envs_.size()) {
      throw py::value_error(fmt::format("vector environment: a journal of {} copies for {}",
                                        journals.size(), envs_.size()));
    }
    Batch scratch;
    scratch.rewards.assign(1, 0.0);
    scratch.terminated.assign(1, 0);
    scratch.truncated.assign(1, 0);
    for (std::size_t i = 0; i < envs_.size(); ++i) {
      const auto entry = journals[i].cast<py::tuple>();
      if (!entry[0].is_none()) reset_copy(i, entry[0].cast<std::uint64_t>());
      const auto events =
          entry[1].cast<py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>>();
      if (events.ndim() != 1)
        throw py::value_error("vector environment: a journal's events are not a 1-D array");
      for (py::ssize_t k = 0; k < events.shape(0); ++k) {
        const int e = events.data()[k];
        if (e < 0) {
          reset_copy(i, std::nullopt);
        } else {
          step_copy(i, e, scratch, 0);
        }
      }
    }
  }

 private:
  struct Journal {
    std::optional<std::uint64_t> seed;
    std::vector<std::int32_t> events;
  };

  Obs reset_copy(std::size_t i, std::optional<std::uint64_t> seed) {
    Obs o = seed ? envs_[i]->reset(*seed) : envs_[i]->reset();
    if (seed) {
      journals_[i] = {seed, {}};
    } else {
      journals_[i].events.push_back(-1);
    }
    needs_reset_[i] = 0;
    return o;
  }

  Obs step_copy(std::size_t i, int action, Batch& b, std::size_t slot) {
    envs::Step<Obs> s = envs_[i]->step(action);
    journals_[i].events.push_back(action);
    b.rewards[slot] = s.reward;
    b.terminated[slot] = s.terminated ? 1 : 0;
    b.truncated[slot] = s.truncated ? 1 : 0;
    needs_reset_[i] = s.done() ? 1 : 0;
    return std::move(s.observation);
  }

  std::vector<std::unique_ptr<envs::BasicEnv<Obs>>> envs_;
  std::vector<Journal> journals_;
  std::vector<char> needs_reset_;
};

/// One vector step from Python, shared by both vector environments: checks that `actions`
/// is a 1-D array of one action per copy, steps with the GIL released, and returns
/// Gymnasium's (observations, rewards, terminated, truncated, infos) with the observations
/// batched by `batch_observations`.
template <class Obs, class BatchObservations>
py::tuple step_vector(
    VectorCore<Obs>& core,
    const py::array_t<long long, py::array::c_style | py::array::forcecast>& actions,
    BatchObservations&& batch_observations) {
  const auto n = static_cast<py::ssize_t>(core.size());
  if (actions.ndim() != 1 || actions.shape(0) != n) {
    throw py::value_error(fmt::format("step: expected {} actions in a 1-D array", n));
  }
  typename VectorCore<Obs>::Batch b;
  {
    py::gil_scoped_release release;
    b = core.step(actions.data());
  }
  py::array_t<double> rewards(n);
  py::array_t<bool> terminated(n), truncated(n);
  for (py::ssize_t i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    rewards.mutable_data()[i] = b.rewards[k];
    terminated.mutable_data()[i] = b.terminated[k] != 0;
    truncated.mutable_data()[i] = b.truncated[k] != 0;
  }
  return py::make_tuple(batch_observations(b.observations), rewards, terminated, truncated,
                        py::dict());
}

}  // namespace pqrl::python
