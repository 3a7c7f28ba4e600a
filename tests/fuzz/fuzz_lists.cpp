// The library's name and list parsers: shards "i/N", discrete-log methods, environment
// kinds, MountainCar rewards, activations, topologies, policy kinds, noise kinds, overlap
// engines. The first byte picks the parser. A parser either refuses with
// std::invalid_argument or accepts a value that names itself back.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "pqrl/dlp/dlog.hpp"
#include "pqrl/envs/dlp/dlp_env.hpp"
#include "pqrl/envs/registry.hpp"
#include "pqrl/learners/agents/agent.hpp"
#include "pqrl/learners/experiment/runner.hpp"
#include "pqrl/learners/policies/dnn_policy.hpp"
#include "pqrl/learners/policies/pqc_model.hpp"
#include "pqrl/learners/svm/argmin_training.hpp"
#include "pqrl/learners/svm/noise.hpp"

namespace {
namespace policies = pqrl::learners::policies;

void check(bool ok) {
  if (!ok) __builtin_trap();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 9) {
      case 0: {
        const auto [i, n] = pqrl::learners::experiment::parse_shard(text);
        check(0 <= i && i < n);
        break;
      }
      case 1:
        (void)pqrl::dlp::parse_dlog_method(text);
        break;
      case 2: {
        // Both spellings are accepted: the id (SL-DLP-v0) and the short name (sl).
        const auto kind = pqrl::learners::agents::parse_env_kind(text);
        check(pqrl::learners::agents::env_kind_name(kind) == text ||
              pqrl::envs::dlp_kind_id(kind) == text);
        break;
      }
      case 3:
        (void)pqrl::envs::parse_mountain_car_reward(text);
        break;
      case 4:
        (void)policies::parse_activation(text);
        break;
      case 5:
        check(policies::topology_name(policies::parse_topology(text)) == text);
        break;
      case 6:
        check(policies::policy_kind_name(policies::parse_policy_kind(text)) == text);
        break;
      case 7:
        (void)pqrl::learners::svm::parse_noise_kind(text);
        break;
      default:
        (void)pqrl::learners::svm::parse_overlap_engine(text);
        break;
    }
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
