// "No heap allocation per gate or per evaluation once a workspace exists": malloc
// (where operator new and Eigen both end) counts calls while a flag is set, and the
// hot calls of the simulator, the adjoint pass and both policies must not allocate
// (outputs pre-sized, as a trainer's buffers are after the first call).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "pqrl/learners/policies/pqc_policy.hpp"
#include "pqrl/quantum/adjoint.hpp"

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

// GCC names an AddressSanitizer build by __SANITIZE_ADDRESS__, clang by __has_feature.
#if defined(__SANITIZE_ADDRESS__)
#define PQRL_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PQRL_ADDRESS_SANITIZER 1
#endif
#endif

// Eigen allocates with std::malloc, not operator new: on glibc (outside sanitizer
// builds, whose allocator owns malloc) count malloc itself, forwarding to glibc's.
#if defined(__GLIBC__) && !defined(PQRL_ADDRESS_SANITIZER)
#define PQRL_COUNTS_MALLOC 1
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* malloc(std::size_t size) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
#endif

namespace {

using namespace pqrl::learners;
namespace quantum = pqrl::quantum;

#ifdef PQRL_COUNTS_MALLOC
#define PQRL_SKIP_UNLESS_COUNTING() (void)0
#else
#define PQRL_SKIP_UNLESS_COUNTING() \
  GTEST_SKIP() << "malloc is not interposable here (non-glibc or sanitizer build)"
#endif

// Allocations made by f().
template <typename F>
long allocations_in(F&& f) {
  allocations = 0;
  counting = true;
  f();
  counting = false;
  return allocations.load();
}

TEST(Allocation, SimulatorAndAdjointPassDoNotAllocate) {
  PQRL_SKIP_UNLESS_COUNTING();
  const auto model = policies::preset_model("cartpole-softmax", 5);
  quantum::Simulator sim(policies::build_circuit(model));
  quantum::AdjointDifferentiator adjoint(4);
  pqrl::Rng rng(1);
  const Eigen::VectorXd p = policies::initial_parameters(model, rng);
  std::vector<double> input{0.1, 0.2, 0.3, 0.4}, diag(16, 0.5), g(118);
  const std::span<const double> circuit_params(p.data(), 118);
  EXPECT_EQ(allocations_in([&] {
              for (int k = 0; k < 10; ++k) {
                input[0] += 0.01;
                sim.bind_parameters(circuit_params);
                sim.bind_input(input);
                sim.run();
                adjoint.gradient(sim, diag, g);
                sim.run_shifted(7, 0.3);
              }
            }),
            0);
}

TEST(Allocation, PolicyCallsDoNotAllocateAfterTheFirst) {
  PQRL_SKIP_UNLESS_COUNTING();
  for (const char* preset : {"cartpole-softmax", "acrobot-raw", "mountaincar-softmax"}) {
    pqrl::Rng rng(2);
    auto policy = policies::make_pqc_policy(policies::preset_model(preset), rng);
    Eigen::VectorXd s = Eigen::VectorXd::Constant(policy->input_dim(), 0.2), probs, g;
    policy->probabilities(s, probs);  // sizes the output buffers
    policy->grad_log_prob(s, 0, g);
    const Eigen::VectorXd params = policy->parameters();
    pqrl::Rng sampling(3);
    EXPECT_EQ(allocations_in([&] {
                for (int k = 0; k < 10; ++k) {
                  s[0] += 0.05;
                  const int a = sample_action(*policy, s, sampling, probs);
                  policy->grad_log_prob(s, a, g);
                  policy->set_parameters(params);
                }
              }),
              0)
        << preset;
  }
}

TEST(Allocation, TheCounterSeesAllocations) {
  PQRL_SKIP_UNLESS_COUNTING();
  // The checks above can fail: a fresh policy allocates, and so does an Eigen vector.
  pqrl::Rng rng(4);
  EXPECT_GT(allocations_in([&] {
              (void)policies::make_pqc_policy(policies::preset_model("cartpole-raw"), rng);
            }),
            0);
  Eigen::VectorXd v;
  EXPECT_GT(allocations_in([&] { v.resize(1000); }), 0);
  // And a policy call whose output must grow allocates.
  auto policy = policies::make_pqc_policy(policies::preset_model("cartpole-softmax", 1), rng);
  Eigen::VectorXd s = Eigen::VectorXd::Zero(4), g;
  EXPECT_GT(allocations_in([&] { policy->grad_log_prob(s, 0, g); }), 0);
}

}  // namespace
