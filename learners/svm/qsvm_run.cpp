#include "pqrl/learners/svm/qsvm_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <stdexcept>
#include <vector>

#include "pqrl/core/random.hpp"
#include "pqrl/dlp/group.hpp"
#include "pqrl/dlp/primes.hpp"
#include "pqrl/envs/dlp/sl_dlp.hpp"
#include "pqrl/learners/svm/geometry.hpp"
#include "pqrl/learners/svm/simulation_oracle.hpp"
#include "pqrl/learners/svm/theorem2.hpp"

namespace pqrl::learners::svm {

namespace {

int f_s_label(const dlp::BigInt& log_x, const dlp::BigInt& s, const dlp::BigInt& order) {
  dlp::BigInt d = (log_x - s) % order;  // NTL's % has the divisor's sign: d ∈ [0, N)
  return 2 * d < order ? +1 : -1;
}

double cpu_now() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

}  // namespace

std::string to_string(QsvmLearner learner) {
  return learner == QsvmLearner::kernel ? "kernel" : "explicit";
}

QsvmLearner parse_qsvm_learner(const std::string& text) {
  if (text == "explicit") return QsvmLearner::explicit_svm;
  if (text == "kernel") return QsvmLearner::kernel;
  throw std::invalid_argument(
      fmt::format("qsvm train: learner '{}' is not explicit or kernel", text));
}

QsvmRunResult run_qsvm(const QsvmRunConfig& o) {
  if (o.bits < 3) throw std::invalid_argument(fmt::format("qsvm train: bits {} < 3", o.bits));
  if (o.test_size < 1)
    throw std::invalid_argument(fmt::format("qsvm train: test size {} < 1", o.test_size));
  if (o.train_size && *o.train_size < 1)
    throw std::invalid_argument(fmt::format("qsvm train: train size {} < 1", *o.train_size));
  const auto start = std::chrono::steady_clock::now();

  // A fresh concept: safe prime of `bits` bits, random generator and secret, all from the seed.
  Rng prime_rng(derive_seed(o.seed, 0));
  const auto prime = dlp::random_safe_prime(o.bits, prime_rng);
  const dlp::Group group(prime.p, prime.p_minus_1);
  Rng concept_rng(derive_seed(o.seed, 1));
  const dlp::BigInt g = group.random_generator(concept_rng);
  const dlp::BigInt s = dlp::random_below(concept_rng, group.order());

  const long n = bits_of_order(group.order());
  const auto proposal = proposed({n, 0.05, 0.1});
  if (!o.t && !proposal.valid_k) {
    throw std::invalid_argument(fmt::format(
        "qsvm train: no proposed k for n = {} bits (k = {} < 1); give t", n, proposal.k));
  }
  const long k = o.t ? k_from_t(n, *o.t) : proposal.k;
  const long m = o.train_size ? *o.train_size : static_cast<long>(proposal.train_size);
  const std::uint64_t shots = o.shots ? *o.shots : static_cast<std::uint64_t>(proposal.shots);
  const NoiseModel noise{o.noise, o.noise == NoiseKind::none ? 0 : shots};

  // The agent interacts with SL-DLP: action +1 on each state, label inferred from the
  // reward. Its simulated circuits read logs from the environment through the oracle.
  envs::SlDlp env(group, g, s);
  SimulationOracle oracle(group, g);
  oracle.attach_environment(env);
  std::vector<TrainingPoint> points;
  points.reserve(static_cast<std::size_t>(m));
  for (long i = 0; i < m; ++i) {
    const auto obs = i == 0 ? env.reset(derive_seed(o.seed, 2)) : env.reset();
    const auto step = env.step(envs::action_plus_one);
    points.push_back({obs.x, step.reward > 0 ? +1 : -1});
  }
  QsvmRunResult r;
  long correct = 0;
  if (o.learner == QsvmLearner::kernel) {
    if (noise.kind != NoiseKind::shots && noise.kind != NoiseKind::none) {
      throw std::invalid_argument(
          fmt::format("qsvm train: the kernel learner takes noise shots or none, not {}",
                      to_string(noise.kind)));
    }
    QuantumKernelConfig kc;
    kc.k = k;
    kc.shots = noise.shots;
    kc.engine = o.engine;
    kc.repair = o.repair;
    kc.smo.c = o.c;
    kc.seed = derive_seed(o.seed, 3);
    const double t0 = cpu_now();
    const QuantumKernelSvm svm(oracle, points, kc);
    const double t1 = cpu_now();
    Rng test_noise(derive_seed(o.seed, 4));
    long noiseless_correct = 0;
    for (long i = 0; i < o.test_size; ++i) {
      const auto obs = env.reset();
      const int label = svm.predict(obs.x, test_noise);
      const int clean = svm.predict_noiseless(obs.x);
      const int truth = env.step(envs::action_of_label(label)).reward > 0 ? label : -label;
      correct += label == truth ? 1 : 0;
      noiseless_correct += clean == truth ? 1 : 0;
    }
    r.cost.training = svm.training_cost();
    const KernelCost per = svm.prediction_cost();
    r.cost.test = {per.state_evolutions * static_cast<std::uint64_t>(o.test_size),
                   per.kernel_entries * static_cast<std::uint64_t>(o.test_size),
                   per.shots * static_cast<std::uint64_t>(o.test_size)};
    r.cost.training_cpu_seconds = t1 - t0;
    r.cost.test_cpu_seconds = cpu_now() - t1;
    r.min_eigenvalue_before = svm.repair().min_eigenvalue_before;
    r.support_vectors = svm.solution().support_vectors;
    r.training_loss = 1.0 - svm.training_accuracy();
    r.noiseless_accuracy =
        static_cast<double>(noiseless_correct) / static_cast<double>(o.test_size);
    r.s_prime = 0;
  } else {
    ArgminConfig config;
    config.k = k;
    config.noise = noise;
    config.engine = o.engine;
    config.seed = derive_seed(o.seed, 3);
    const double t0 = cpu_now();
    const auto trained = train_argmin(oracle, points, config);
    const double t1 = cpu_now();

    // Test: fresh states, each answered once by the noisy classifier; the reward says
    // whether it was right.
    const QuantumSvmClassifier classifier(oracle, k, trained.s_prime, noise);
    Rng test_noise(derive_seed(o.seed, 4));
    for (long i = 0; i < o.test_size; ++i) {
      const auto obs = env.reset();
      // The adversary is told the true label f_s(x) (+1 iff log x ∈ [s, s + (p−1)/2)).
      const int label = noise.kind == NoiseKind::adversarial
                            ? classifier.predict(
                                  obs.x, f_s_label(oracle.log(obs.x), s, group.order()), test_noise)
                            : classifier.predict(obs.x, test_noise);
      correct += env.step(envs::action_of_label(label)).reward > 0 ? 1 : 0;
    }
    const QsvmGeometry geometry(group.order(), k);
    r.s_prime = trained.s_prime;
    r.distance = cyclic_distance(trained.s_prime, s, group.order());
    r.training_loss = trained.loss;
    r.noiseless_accuracy = geometry.noiseless_accuracy(trained.s_prime, s);
    // As the state-vector engine spends it: |X| variational supports, and each pair
    // walks its feature state (|X|² evolutions); R shots per overlap; one evaluation
    // per test state.
    const auto mu = static_cast<std::uint64_t>(m);
    r.cost.training = {mu + mu * mu, mu * mu, noise.shots * mu * mu};
    const auto tests = static_cast<std::uint64_t>(o.test_size);
    r.cost.test = {tests, tests, noise.shots * tests};
    r.cost.training_cpu_seconds = t1 - t0;
    r.cost.test_cpu_seconds = cpu_now() - t1;
  }
  r.config = o;
  r.p = group.p();
  r.g = g;
  r.s = s;
  r.n = n;
  r.k = k;
  r.train_size = m;
  r.shots = noise.shots;
  r.delta = QsvmGeometry(group.order(), k).delta();
  r.test_accuracy = static_cast<double>(correct) / static_cast<double>(o.test_size);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

namespace {

nlohmann::json cost_json(const KernelCost& c) {
  return {{"state_evolutions", c.state_evolutions},
          {"overlap_estimates", c.kernel_entries},
          {"shots", c.shots}};
}

}  // namespace

nlohmann::json to_json(const QsvmRunResult& r) {
  const std::uint64_t seed = r.config.seed;
  nlohmann::json j = {{"bits", r.config.bits},
                      {"seed", seed},
                      {"child_seeds",
                       {{"prime", derive_seed(seed, 0)},
                        {"concept", derive_seed(seed, 1)},
                        {"environment", derive_seed(seed, 2)},
                        {"training_noise", derive_seed(seed, 3)},
                        {"test_noise", derive_seed(seed, 4)}}},
                      {"p", dlp::to_string(r.p)},
                      {"g", dlp::to_string(r.g)},
                      {"n", r.n},
                      {"k", r.k},
                      {"Delta", r.delta},
                      {"train_size", r.train_size},
                      {"noise", to_string(r.config.noise)},
                      {"shots", r.shots},
                      {"engine", to_string(r.config.engine)},
                      {"s", dlp::to_string(r.s)},
                      {"s_prime", dlp::to_string(r.s_prime)},
                      {"distance", r.distance},
                      {"training_loss", r.training_loss},
                      {"test_size", r.config.test_size},
                      {"test_accuracy", r.test_accuracy},
                      {"noiseless_accuracy", r.noiseless_accuracy},
                      {"seconds", r.seconds}};
  if (r.config.learner == QsvmLearner::kernel) {
    // No s' in the implicit model; its repair and costs instead.
    j.erase("s_prime");
    j.erase("distance");
    j["learner"] = to_string(r.config.learner);
    j["repair"] = to_string(r.config.repair);
    j["C"] = r.config.c;
    j["min_eigenvalue_before_repair"] = r.min_eigenvalue_before;
    j["support_vectors"] = r.support_vectors;
    j["cost"] = {{"training", cost_json(r.cost.training)},
                 {"test", cost_json(r.cost.test)},
                 {"training_cpu_seconds", r.cost.training_cpu_seconds},
                 {"test_cpu_seconds", r.cost.test_cpu_seconds}};
  }
  return j;
}

std::vector<NoiseComparisonRow> compare_noise_models(const QsvmRunConfig& base,
                                                     const std::vector<std::uint64_t>& shots,
                                                     int seeds) {
  if (seeds < 1) throw std::invalid_argument(fmt::format("qsvm noise: seeds {} < 1", seeds));
  if (shots.empty()) throw std::invalid_argument("qsvm noise: no shot counts given");
  std::vector<NoiseComparisonRow> rows;
  for (const std::uint64_t R : shots) {
    if (R == 0) throw std::invalid_argument("qsvm noise: shots 0 (need R >= 1)");
    for (const NoiseKind kind : {NoiseKind::bounded, NoiseKind::shots, NoiseKind::adversarial}) {
      NoiseComparisonRow row;
      row.shots = R;
      row.noise = kind;
      for (int seed = 0; seed < seeds; ++seed) {
        QsvmRunConfig config = base;
        config.seed = static_cast<std::uint64_t>(seed);
        config.noise = kind;
        config.shots = R;
        const QsvmRunResult r = run_qsvm(config);
        row.training_loss += r.training_loss / seeds;
        row.test_accuracy += r.test_accuracy / seeds;
        row.noiseless_accuracy += r.noiseless_accuracy / seeds;
        row.worst_noiseless_accuracy = std::min(row.worst_noiseless_accuracy, r.noiseless_accuracy);
      }
      rows.push_back(row);
    }
  }
  return rows;
}

std::string noise_comparison_table(const std::vector<NoiseComparisonRow>& rows) {
  std::string out =
      fmt::format("{:>12}  {:<12}  {:>13}  {:>13}  {:>18}  {:>16}\n", "shots R", "noise",
                  "training loss", "test accuracy", "noiseless accuracy", "worst noiseless");
  for (const auto& r : rows) {
    out += fmt::format("{:>12}  {:<12}  {:>13.4f}  {:>13.4f}  {:>18.4f}  {:>16.4f}\n", r.shots,
                       to_string(r.noise), r.training_loss, r.test_accuracy, r.noiseless_accuracy,
                       r.worst_noiseless_accuracy);
  }
  return out;
}

std::vector<LearnerComparisonRow> compare_learners(const QsvmRunConfig& base, int seeds) {
  if (seeds < 1) throw std::invalid_argument(fmt::format("qsvm learners: seeds {} < 1", seeds));
  std::vector<LearnerComparisonRow> rows;
  for (const QsvmLearner learner : {QsvmLearner::explicit_svm, QsvmLearner::kernel}) {
    LearnerComparisonRow row;
    row.learner = learner;
    for (int seed = 0; seed < seeds; ++seed) {
      QsvmRunConfig config = base;
      config.seed = static_cast<std::uint64_t>(seed);
      config.learner = learner;
      const QsvmRunResult r = run_qsvm(config);
      const double w = 1.0 / seeds;
      row.test_accuracy += w * r.test_accuracy;
      row.noiseless_accuracy += w * r.noiseless_accuracy;
      row.state_evolutions += w * static_cast<double>(r.cost.training.state_evolutions);
      row.overlap_estimates += w * static_cast<double>(r.cost.training.kernel_entries);
      row.shots += w * static_cast<double>(r.cost.training.shots);
      row.training_cpu_seconds += w * r.cost.training_cpu_seconds;
      row.test_cpu_seconds += w * r.cost.test_cpu_seconds;
      row.min_eigenvalue_before += w * r.min_eigenvalue_before;
      row.worst_eigenvalue_before =
          seed == 0 ? r.min_eigenvalue_before
                    : std::min(row.worst_eigenvalue_before, r.min_eigenvalue_before);
      row.support_vectors += w * static_cast<double>(r.support_vectors);
    }
    rows.push_back(row);
  }
  return rows;
}

std::string learner_comparison_table(const std::vector<LearnerComparisonRow>& rows) {
  std::string out = fmt::format(
      "{:<9}  {:>9}  {:>9}  {:>10}  {:>10}  {:>10}  {:>9}  {:>9}  {:>10}  {:>10}  {:>8}\n",
      "learner", "test acc", "noiseless", "evolutions", "overlaps", "shots", "train cpu",
      "test cpu", "mean λmin", "worst λmin", "SVs");
  for (const auto& r : rows) {
    out += fmt::format(
        "{:<9}  {:>9.4f}  {:>9.4f}  {:>10.4g}  {:>10.4g}  {:>10.4g}  {:>8.3f}s  {:>8.3f}s  "
        "{:>10.3g}  {:>10.3g}  {:>8.1f}\n",
        to_string(r.learner), r.test_accuracy, r.noiseless_accuracy, r.state_evolutions,
        r.overlap_estimates, r.shots, r.training_cpu_seconds, r.test_cpu_seconds,
        r.min_eigenvalue_before, r.worst_eigenvalue_before, r.support_vectors);
  }
  return out;
}

}  // namespace pqrl::learners::svm
