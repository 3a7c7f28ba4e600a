// Multi-step, bit-for-bit regression of the classic-control environments against a
// SECOND implementation written in this file, straight from the equations of
// /work/shared/facts/classic_control.md (Gymnasium's, operation order included), in a
// different shape (numpy-like whole-vector RK4, plain functions on std::vector).
// Agreement to the last bit over long trajectories with mixed actions guards against
// transcription slips in either; the pure-Python transcription of
// classic_control_reference.py gives the third opinion checked in the last tests.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

#include "pqrl/core/random.hpp"
#include "pqrl/envs/acrobot.hpp"
#include "pqrl/envs/cart_pole.hpp"
#include "pqrl/envs/mountain_car.hpp"

namespace {

using Vec = std::vector<double>;
const double pi = std::numbers::pi;

// ---- CartPole, as the facts file writes it ----
Vec cartpole_step(const Vec& s, int action) {
  const double gravity = 9.8, masscart = 1.0, masspole = 0.1, length = 0.5, force_mag = 10.0,
               tau = 0.02;
  const double total_mass = masspole + masscart;
  const double polemass_length = masspole * length;
  double x = s[0], x_dot = s[1], theta = s[2], theta_dot = s[3];
  const double force = action == 1 ? force_mag : -force_mag;
  const double costheta = std::cos(theta), sintheta = std::sin(theta);
  const double temp = (force + polemass_length * (theta_dot * theta_dot) * sintheta) / total_mass;
  const double thetaacc = (gravity * sintheta - costheta * temp) /
                          (length * (4.0 / 3.0 - masspole * (costheta * costheta) / total_mass));
  const double xacc = temp - polemass_length * thetaacc * costheta / total_mass;
  x = x + tau * x_dot;
  x_dot = x_dot + tau * xacc;
  theta = theta + tau * theta_dot;
  theta_dot = theta_dot + tau * thetaacc;
  return {x, x_dot, theta, theta_dot};
}

bool cartpole_done(const Vec& s) {
  const double thr = 12 * 2 * pi / 360;
  return s[0] < -2.4 || s[0] > 2.4 || s[2] < -thr || s[2] > thr;
}

// ---- MountainCar ----
Vec mountaincar_step(const Vec& s, int action) {
  double position = s[0], velocity = s[1];
  velocity = velocity + ((action - 1) * 0.001 + std::cos(3 * position) * (-0.0025));
  velocity = std::fmin(std::fmax(velocity, -0.07), 0.07);
  position = position + velocity;
  position = std::fmin(std::fmax(position, -1.2), 0.6);
  if (position == -1.2 && velocity < 0) velocity = 0;
  return {position, velocity};
}

// ---- Acrobot ----
bool use_pow = true;  // false: square with x*x instead (to show the test can tell them apart)
double sq(double x) {
  volatile double two = 2.0;
  return use_pow ? std::pow(x, two) : x * x;
}

Vec dsdt(const Vec& y) {
  const double m1 = 1.0, m2 = 1.0, l1 = 1.0, lc1 = 0.5, lc2 = 0.5, I1 = 1.0, I2 = 1.0, g = 9.8;
  const double a = y[4], theta1 = y[0], theta2 = y[1], dtheta1 = y[2], dtheta2 = y[3];
  const double d1 =
      m1 * sq(lc1) + m2 * (sq(l1) + sq(lc2) + 2 * l1 * lc2 * std::cos(theta2)) + I1 + I2;
  const double d2 = m2 * (sq(lc2) + l1 * lc2 * std::cos(theta2)) + I2;
  const double phi2 = m2 * lc2 * g * std::cos(theta1 + theta2 - pi / 2.0);
  const double phi1 = -m2 * l1 * lc2 * sq(dtheta2) * std::sin(theta2) -
                      2 * m2 * l1 * lc2 * dtheta2 * dtheta1 * std::sin(theta2) +
                      (m1 * lc1 + m2 * l1) * g * std::cos(theta1 - pi / 2) + phi2;
  const double ddtheta2 =
      (a + d2 / d1 * phi1 - m2 * l1 * lc2 * sq(dtheta1) * std::sin(theta2) - phi2) /
      (m2 * sq(lc2) + I2 - sq(d2) / d1);
  const double ddtheta1 = -(d2 * ddtheta2 + phi1) / d1;
  return {dtheta1, dtheta2, ddtheta1, ddtheta2, 0.0};
}

// numpy-style vector helpers: y + c*k and the RK4 combination.
Vec axpy(const Vec& y, double c, const Vec& k) {
  Vec out(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) out[i] = y[i] + c * k[i];
  return out;
}

Vec acrobot_step(const Vec& s, int action) {
  const double torques[3] = {-1.0, 0.0, 1.0};
  const Vec y0 = {s[0], s[1], s[2], s[3], torques[action]};
  const double dt = 0.2 - 0;
  const double dt2 = dt / 2.0;
  const Vec k1 = dsdt(y0);
  const Vec k2 = dsdt(axpy(y0, dt2, k1));
  const Vec k3 = dsdt(axpy(y0, dt2, k2));
  const Vec k4 = dsdt(axpy(y0, dt, k3));
  Vec sum(5);
  for (std::size_t i = 0; i < 5; ++i) sum[i] = k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i];
  Vec ns = axpy(y0, dt / 6.0, sum);
  ns.resize(4);
  for (int i = 0; i < 2; ++i) {
    while (ns[i] > pi) ns[i] = ns[i] - (pi - -pi);
    while (ns[i] < -pi) ns[i] = ns[i] + (pi - -pi);
  }
  ns[2] = std::fmin(std::fmax(ns[2], -4 * pi), 4 * pi);
  ns[3] = std::fmin(std::fmax(ns[3], -9 * pi), 9 * pi);
  return ns;
}

bool acrobot_done(const Vec& s) { return -std::cos(s[0]) - std::cos(s[1] + s[0]) > 1.0; }

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

Vec to_vec(const Eigen::VectorXd& v) { return Vec(v.begin(), v.end()); }

// Runs `env` and the reference from `start` under random actions (seeded), for at
// most `steps` steps or until the reference says done; returns the number of steps
// taken, or −1 if a state component or the termination flag ever differed by a bit.
template <class Step, class Done>
int agreeing_steps(pqrl::envs::Env& env, Vec start, int steps, int num_actions, std::uint64_t seed,
                   Step step, Done done) {
  pqrl::Rng rng(seed);
  env.set_state(
      Eigen::Map<const Eigen::VectorXd>(start.data(), static_cast<Eigen::Index>(start.size())));
  Vec s = start;
  for (int t = 0; t < steps; ++t) {
    const int action =
        static_cast<int>(pqrl::uniform_below(rng, static_cast<std::uint64_t>(num_actions)));
    s = step(s, action);
    const auto r = env.step(action);
    const Vec mine = to_vec(env.state());
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (!same_bits(mine[i], s[i])) return -1;
    }
    if (r.terminated != done(s)) return -1;
    if (r.terminated) return t + 1;
  }
  return steps;
}

TEST(ClassicControlReference, CartPoleAgreesBitForBitOverWholeEpisodes) {
  pqrl::envs::CartPole env;
  pqrl::Rng starts(1);
  for (int episode = 0; episode < 200; ++episode) {
    Vec start(4);
    for (double& x : start) x = pqrl::uniform(starts, -0.05, 0.05);
    // Alternating-ish random pushes keep episodes going for tens of steps.
    const int n = agreeing_steps(env, start, 500, 2, 100 + episode, cartpole_step, cartpole_done);
    ASSERT_GT(n, 0) << "episode " << episode << " diverged";
  }
  // A long balanced trajectory (the linear controller of cart_pole_test.cpp) over 500 steps.
  env.set_state(Eigen::Vector4d(0.01, -0.02, 0.03, 0.04));
  Vec s = {0.01, -0.02, 0.03, 0.04};
  for (int t = 0; t < 500; ++t) {
    const int action = s[2] + 0.5 * s[3] + 0.01 * s[0] + 0.1 * s[1] > 0 ? 1 : 0;
    s = cartpole_step(s, action);
    env.step(action);
    const Vec mine = to_vec(env.state());
    for (int i = 0; i < 4; ++i)
      ASSERT_TRUE(same_bits(mine[i], s[i])) << "step " << t << " component " << i;
  }
}

TEST(ClassicControlReference, MountainCarAgreesBitForBitOver200Steps) {
  pqrl::envs::MountainCar env;
  pqrl::Rng starts(2);
  for (int episode = 0; episode < 200; ++episode) {
    const Vec start = {pqrl::uniform(starts, -1.2, 0.49), pqrl::uniform(starts, -0.07, 0.07)};
    const int n = agreeing_steps(env, start, 200, 3, 300 + episode, mountaincar_step,
                                 [](const Vec& s) { return s[0] >= 0.5 && s[1] >= 0; });
    ASSERT_GT(n, 0) << "episode " << episode << " diverged";
  }
}

TEST(ClassicControlReference, AcrobotAgreesBitForBitOver500Steps) {
  use_pow = true;
  pqrl::envs::Acrobot env;
  pqrl::Rng starts(3);
  for (int episode = 0; episode < 40; ++episode) {
    Vec start(4);
    for (double& x : start) x = pqrl::uniform(starts, -0.1, 0.1);
    const int n = agreeing_steps(env, start, 500, 3, 500 + episode, acrobot_step, acrobot_done);
    ASSERT_GT(n, 0) << "episode " << episode << " diverged";
  }
  // Energetic starts (fast spins) exercise wrapping and clipping on every step.
  for (int episode = 0; episode < 40; ++episode) {
    const Vec start = {pqrl::uniform(starts, -pi, pi), pqrl::uniform(starts, -pi, pi),
                       pqrl::uniform(starts, -12, 12), pqrl::uniform(starts, -28, 28)};
    const int n = agreeing_steps(env, start, 500, 3, 900 + episode, acrobot_step, acrobot_done);
    ASSERT_GT(n, 0) << "episode " << episode << " diverged";
  }
}

TEST(ClassicControlReference, AcrobotSquaresWithPowNotMultiplication) {
  // The same comparison with the reference squaring by x*x must break somewhere: it
  // shows the bit-for-bit test above can tell pow(x, 2.0) from x*x, and that ours is pow.
  use_pow = false;
  pqrl::envs::Acrobot env;
  pqrl::Rng starts(4);
  int diverged = 0;
  for (int episode = 0; episode < 40; ++episode) {
    const Vec start = {pqrl::uniform(starts, -pi, pi), pqrl::uniform(starts, -pi, pi),
                       pqrl::uniform(starts, -12, 12), pqrl::uniform(starts, -28, 28)};
    const int n = agreeing_steps(env, start, 500, 3, 1300 + episode, acrobot_step, acrobot_done);
    if (n < 0) ++diverged;
  }
  use_pow = true;
  EXPECT_GT(diverged, 0);
}

// ---- Third opinion: the pure-Python transcription (classic_control_reference.py) ----

// The fixed action sequence of the Python script.
int action_at(long long t, int n) { return static_cast<int>(((t * 1103515245 + 12345) >> 8) % n); }

// Steps `env` from `start`; restarts from the current state when an episode ends, so the
// dynamics run on (the Python script never stops).
Vec run_env(pqrl::envs::Env& env, const Vec& start, int steps, bool balance) {
  env.set_state(
      Eigen::Map<const Eigen::VectorXd>(start.data(), static_cast<Eigen::Index>(start.size())));
  for (int t = 0; t < steps; ++t) {
    const Vec s = to_vec(env.state());
    const int action = balance ? (s[2] + 0.5 * s[3] + 0.01 * s[0] + 0.1 * s[1] > 0 ? 1 : 0)
                               : action_at(t, env.num_actions());
    if (env.step(action).terminated) env.set_state(env.state());
  }
  return to_vec(env.state());
}

void expect_bits(const Vec& got, const Vec& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_TRUE(same_bits(got[i], want[i]))
        << "component " << i << ": " << std::hexfloat << got[i] << " vs " << want[i];
  }
}

TEST(ClassicControlReference, AgreesWithThePythonTranscriptionBitForBit) {
  pqrl::envs::CartPole cart_pole;
  expect_bits(
      run_env(cart_pole, {0.01, -0.02, 0.03, 0.04}, 12, false),
      {-0x1.71c6bf92e0a46p-7, -0x1.ad89fc086aadbp-2, 0x1.5166491f19d4ap-4, 0x1.a995782de46aep-1});
  expect_bits(
      run_env(cart_pole, {0.01, -0.02, 0.03, 0.04}, 500, true),
      {0x1.504e04d1c8e53p+0, -0x1.d44fc158095d8p-6, -0x1.8f636eae5fe96p-8, 0x1.d5aea3fa8fae0p-3});
  pqrl::envs::MountainCar mountain_car;
  expect_bits(run_env(mountain_car, {-0.5, 0.0}, 200, false),
              {-0x1.17122bb23f380p-1, 0x1.c8e91705c9149p-11});
  pqrl::envs::Acrobot acrobot;
  expect_bits(
      run_env(acrobot, {0.05, -0.03, 0.02, -0.01}, 500, false),
      {-0x1.946656c13a886p-3, 0x1.7a9c683807876p-2, 0x1.1f0aee161055ap+0, -0x1.de5d992a8a456p+0});
  expect_bits(
      run_env(acrobot, {1.0, -2.0, 10.0, -25.0}, 500, false),
      {0x1.8025e95267680p-6, -0x1.8af7bd2ee7270p-1, -0x1.e8a07347177e3p+1, 0x1.14af338544a6cp+3});
}

}  // namespace
