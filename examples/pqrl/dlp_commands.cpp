// dlp command group: isprime, prime, generator, dlog, label. A thin layer over
// dlp/: parse decimal integers of any size, call the library, print the value
// (or one JSON object with --json; big integers as decimal strings).
#include <fmt/format.h>

#include <charconv>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "examples/pqrl/cli.hpp"
#include "pqrl/core/parallel.hpp"
#include "pqrl/dlp/bigint.hpp"
#include "pqrl/dlp/concept.hpp"
#include "pqrl/dlp/dlog.hpp"
#include "pqrl/dlp/factorization.hpp"
#include "pqrl/dlp/group.hpp"
#include "pqrl/dlp/index_calculus.hpp"
#include "pqrl/dlp/primality.hpp"
#include "pqrl/dlp/primes.hpp"

namespace pqrl::cli {

namespace {

nlohmann::json factorization_json(const dlp::Factorization& factorization) {
  nlohmann::json list = nlohmann::json::array();
  for (const dlp::PrimePower& pp : factorization) {
    list.push_back({{"prime", dlp::to_string(pp.prime)}, {"exponent", pp.exponent}});
  }
  return list;
}

void add_isprime(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "isprime", "Print 'prime' or 'composite' for a decimal integer N (BPSW test)");
  auto n_text = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("N", *n_text, "decimal integer, any size")->required();
  cmd->add_flag("--json", *json, "print one JSON object");
  cmd->callback([n_text, json] {
    const dlp::BigInt n = dlp::parse_bigint(*n_text, "N");
    if (n < 0) throw UsageError("isprime: N = " + *n_text + " is negative");
    const bool prime = dlp::is_prime(n);
    if (*json) {
      print_json({{"n", dlp::to_string(n)}, {"prime", prime}});
    } else {
      std::cout << (prime ? "prime" : "composite") << '\n';
    }
  });
}

void add_prime(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "prime", "Print a random prime of exactly B bits (optionally safe, or with smooth p-1)");
  struct Options {
    long bits = 0;
    bool safe = false;
    std::optional<std::uint64_t> smooth;
    std::uint64_t seed = 0;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  add_integer(cmd, "--bits", o->bits, "bit length B of the prime")->required();
  auto* safe = cmd->add_flag("--safe", o->safe, "a safe prime p = 2q+1 with q prime");
  auto* smooth = add_integer(cmd, "--smooth", o->smooth,
                             "p-1 with every prime factor below BOUND (factorization known)");
  safe->excludes(smooth);
  add_integer(cmd, "--seed", o->seed, "seed of the generator")->capture_default_str();
  cmd->add_flag("--json", o->json,
                "print {p, bits, kind, seed, p_minus_1: [{prime, exponent}] or null}");
  cmd->callback([o] {
    Rng rng(o->seed);
    dlp::BigInt p;
    std::optional<dlp::Factorization> p_minus_1;
    std::string kind = "random";
    if (o->safe) {
      auto result = dlp::random_safe_prime(o->bits, rng);
      p = result.p;
      p_minus_1 = result.p_minus_1;
      kind = "safe";
    } else if (o->smooth) {
      auto result = dlp::random_smooth_prime(o->bits, *o->smooth, rng);
      p = result.p;
      p_minus_1 = result.p_minus_1;
      kind = "smooth";
    } else {
      p = dlp::random_prime(o->bits, rng);
      if (o->json) {
        // A bounded attempt: p − 1 of a random large prime is usually not factorable.
        try {
          p_minus_1 = dlp::factor(p - 1, dlp::FactorLimits{1U << 16, 1U << 22});
        } catch (const std::domain_error&) {
          p_minus_1.reset();
        }
      }
    }
    if (o->json) {
      nlohmann::json out{
          {"p", dlp::to_string(p)}, {"bits", NTL::NumBits(p)}, {"kind", kind}, {"seed", o->seed}};
      out["p_minus_1"] = p_minus_1 ? factorization_json(*p_minus_1) : nlohmann::json(nullptr);
      if (o->smooth) out["smoothness_bound"] = *o->smooth;
      print_json(out);
    } else {
      std::cout << p << '\n';
    }
  });
}

// Elapsed time on stderr while a library call that reports nothing runs (factoring
// p - 1): silent for the first second, then one line a second naming the phase.
class ElapsedReporter {
 public:
  ElapsedReporter(std::string command, std::string phase)
      : command_(std::move(command)), phase_(std::move(phase)), thread_([this] { watch(); }) {}
  ElapsedReporter(const ElapsedReporter&) = delete;
  ElapsedReporter& operator=(const ElapsedReporter&) = delete;
  ~ElapsedReporter() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  /// The phase the next lines name.
  void phase(std::string text) {
    std::lock_guard<std::mutex> lock(mutex_);
    phase_ = std::move(text);
  }

 private:
  void watch() {
    const auto start = std::chrono::steady_clock::now();
    std::unique_lock<std::mutex> lock(mutex_);
    for (int second = 1;; ++second) {
      if (wake_.wait_until(lock, start + std::chrono::seconds(second), [this] { return done_; }))
        return;
      std::cerr << fmt::format("pqrl {}: {}, {} s elapsed\n", command_, phase_, second);
    }
  }

  std::string command_, phase_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  std::thread thread_;  // last: starts after the members it reads
};

// --factorization "2,3,3,5" or "2,3^2,5": the primes of p - 1 (repeats or exponents),
// in any order; checked against p - 1 by the library (primality and product).
dlp::Factorization parse_factorization(const std::vector<std::string>& items) {
  std::map<dlp::BigInt, long> powers;
  for (const std::string& item : items) {
    const auto caret = item.find('^');
    const dlp::BigInt q = dlp::parse_bigint(item.substr(0, caret), "--factorization");
    long e = 1;
    if (caret != std::string::npos) {
      const std::string exponent = item.substr(caret + 1);
      const auto* end = exponent.data() + exponent.size();
      const auto [ptr, ec] = std::from_chars(exponent.data(), end, e);
      if (exponent.empty() || ptr != end || ec != std::errc() || e < 1)
        throw UsageError(
            fmt::format("--factorization: '{}' is not a prime or prime^exponent "
                        "with an exponent >= 1",
                        item));
    }
    if (q < 2) {
      throw UsageError(fmt::format("--factorization: {} is not a prime", dlp::to_string(q)));
    }
    powers[q] += e;
  }
  dlp::Factorization factorization;
  for (const auto& [q, e] : powers) factorization.push_back({q, e});
  return factorization;
}

void add_generator(CLI::App& app) {
  auto* cmd = app.add_subcommand("generator",
                                 "Print the smallest (or a random) generator of Z_p^*; factors "
                                 "p-1 itself unless --factorization gives it");
  struct Options {
    std::string p;
    std::vector<std::string> factorization;
    bool random = false;
    std::uint64_t seed = 0;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("--p", o->p, "the prime p (decimal)")->required();
  cmd->add_option("--factorization", o->factorization,
                  "the prime factors of p-1, comma-separated (repeated, or as q^e); checked: "
                  "each must be prime and their product p-1")
      ->delimiter(',')
      ->type_name("Q[^E],...");
  auto* random =
      cmd->add_flag("--random", o->random, "a uniformly random generator instead of the smallest");
  add_integer(cmd, "--seed", o->seed, "seed for --random")->capture_default_str()->needs(random);
  cmd->add_flag("--json", o->json, "print {p, g, random, seed}");
  cmd->callback([o] {
    dlp::BigInt p = dlp::parse_bigint(o->p, "--p");
    std::optional<dlp::Factorization> given;
    if (!o->factorization.empty()) given = parse_factorization(o->factorization);
    // Factoring a hard p - 1 can take minutes: say so on stderr after the first second.
    ElapsedReporter reporter("generator",
                             fmt::format("factoring p - 1 ({} bits)", NTL::NumBits(p)));
    std::optional<dlp::Group> group;
    try {
      group = given ? dlp::Group(std::move(p), *given) : dlp::Group(std::move(p));
    } catch (const std::domain_error& e) {
      const std::string what = e.what();
      if (!given && what.find("pass the factorization") != std::string::npos)
        throw UsageError(what + " (--factorization Q1,Q2,...)");
      throw;
    }
    reporter.phase("searching for a generator");
    dlp::BigInt g;
    if (o->random) {
      Rng rng(o->seed);
      g = group->random_generator(rng);
    } else {
      g = group->smallest_generator();
    }
    if (o->json) {
      nlohmann::json out{
          {"p", dlp::to_string(group->p())}, {"g", dlp::to_string(g)}, {"random", o->random}};
      if (o->random) out["seed"] = o->seed;
      print_json(out);
    } else {
      std::cout << g << '\n';
    }
  });
}

// The work `dlog` and `label` may spend unless --budget says otherwise: 10^10 group
// operations, about 20 s for p < 2^64 and about 10 minutes for larger p at the rates of
// dlp/README.md. Every dlog the tests and the separation experiment's primes (up to 128
// bits) ask for fits; a 1024-bit safe prime, which would need about 2^512, is refused at
// once instead of running forever without output.
constexpr std::uint64_t default_dlog_budget = 10'000'000'000ULL;

// "3.2 s", "4.1 h", "2.3e+145 years": a duration for messages.
std::string duration_text(double seconds) {
  if (seconds < 120) return fmt::format("{:.2g} s", seconds);
  if (seconds < 7200) return fmt::format("{:.2g} min", seconds / 60);
  if (seconds < 172800) return fmt::format("{:.2g} h", seconds / 3600);
  if (seconds < 3.15e7 * 2) return fmt::format("{:.2g} days", seconds / 86400);
  return fmt::format("{:.2g} years", seconds / 3.15e7);
}

// The budget of a dlog or label call: --budget when given (then a budget too small is
// exit 3 after spending it, as documented), else the default, refused up front (exit 2)
// when the estimate of the work exceeds it.
std::uint64_t dlog_budget(const std::optional<std::uint64_t>& given, const dlp::Group& group,
                          const dlp::BigInt& g, const dlp::DlogOptions& options,
                          const char* command) {
  if (given) return *given;
  const double estimate = dlp::expected_dlog_work(group, g, options);
  if (estimate > static_cast<double>(default_dlog_budget)) {
    const double step_seconds = NTL::NumBits(group.p()) <= 64 ? 1.8e-9 : 6.0e-8;
    throw UsageError(fmt::format(
        "{}: this discrete log needs an estimated {:.2g} group operations (about {} of CPU), "
        "more than the default budget of {}; pass --budget N to allow more",
        command, estimate, duration_text(estimate * step_seconds), default_dlog_budget));
  }
  return default_dlog_budget;
}

// Progress on stderr for long runs: nothing during the first second, then at most
// one line a second with the phase, its fraction and an ETA from its own rate.
class ProgressPrinter {
 public:
  void operator()(std::string_view phase, double fraction) {
    const auto now = std::chrono::steady_clock::now();
    if (phase != phase_) {
      phase_ = std::string(phase);
      phase_start_ = now;
    }
    if (now - start_ < std::chrono::seconds(1) || now - last_ < std::chrono::seconds(1)) return;
    last_ = now;
    const double in_phase = std::chrono::duration<double>(now - phase_start_).count();
    std::string eta = "ETA unknown";
    if (fraction > 0.01 && fraction < 1) {
      eta = fmt::format("ETA {:.0f} s", in_phase * (1 - fraction) / fraction);
    }
    std::cerr << fmt::format("pqrl dlog: {} {:.0f}%, {}, {:.1f} s elapsed\n", phase_,
                             100 * fraction, eta,
                             std::chrono::duration<double>(now - start_).count());
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_{};
  std::chrono::steady_clock::time_point phase_start_ = start_;
  std::string phase_;
};

void add_dlog(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "dlog",
      "Print y in [0, p-2] with g^y = x mod p; or build (--precompute) and reuse (--table) an "
      "index-calculus precomputation. Without --budget, a log whose estimated work exceeds "
      "the default budget is refused at once (exit 2); exit 3 when a budget runs out.");
  struct Options {
    std::string p, g, x;
    std::string method = "auto";
    std::uint64_t seed = 0;
    std::optional<std::uint64_t> budget;
    int threads = 1;
    std::string precompute, table;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("--p", o->p, "the prime p (decimal)")->required();
  cmd->add_option("--g", o->g, "the base g in [1, p-1]")->required();
  auto* x_option = cmd->add_option("--x", o->x, "the element x in [1, p-1]");
  cmd->add_option("--method", o->method,
                  "auto, bsgs, rho, pohlig-hellman or index-calculus (default auto: index "
                  "calculus where it is faster than rho)");
  add_integer(cmd, "--seed", o->seed,
              "seed of the random choices (rho's walks, index calculus's descents); the "
              "answer does not depend on it")
      ->capture_default_str();
  add_integer(cmd, "--budget", o->budget,
              "work allowed, in group operations (index calculus converted at measured "
              "rates); when it runs out: exit 3")
      ->default_str(std::to_string(default_dlog_budget));
  add_integer(cmd, "--threads", o->threads, "worker threads for index calculus")
      ->check(bounded(1, max_threads))
      ->capture_default_str();
  auto* precompute = cmd->add_option(
      "--precompute", o->precompute,
      "build the index-calculus table for (p, g) and save it to FILE (no --x needed)");
  auto* table = cmd->add_option("--table", o->table,
                                "reuse the table in FILE (built by --precompute for this p, g)");
  precompute->excludes(table);
  precompute->excludes(x_option);
  cmd->add_flag("--json", o->json,
                "print {p, g, x, y, method, method_used, work, seconds, outcome} (with "
                "--precompute: {p, g, file, work, seconds, factor_base, relations, known_logs})");
  cmd->callback([o] {
    const dlp::DlogMethod method = dlp::parse_dlog_method(o->method);
    const dlp::Group group(dlp::parse_bigint(o->p, "--p"));
    const dlp::BigInt g = dlp::parse_bigint(o->g, "--g");
    ProgressPrinter printer;
    auto progress = [&printer](std::string_view phase, double fraction) {
      printer(phase, fraction);
    };
    if (!o->precompute.empty()) {
      dlp::IndexCalculusOptions options;
      options.threads = o->threads;
      options.seed = o->seed;
      options.progress = progress;
      dlp::DlogOptions estimate;
      estimate.method = dlp::DlogMethod::index_calculus;
      // Outside 2^16 < p < 2^200 the precomputation refuses p itself, naming the range.
      const long bits = NTL::NumBits(group.p());
      const std::uint64_t budget =
          bits > 16 && bits <= 200 ? dlog_budget(o->budget, group, g, estimate, "dlog --precompute")
                                   : o->budget.value_or(default_dlog_budget);
      dlp::detail::WorkMeter meter(budget);
      std::optional<dlp::IndexCalculusTable> built;
      try {
        built = dlp::IndexCalculusTable::build(group, g, options, &meter);
      } catch (const dlp::detail::BudgetExhausted&) {
        if (o->json) {
          print_json({{"p", dlp::to_string(group.p())},
                      {"g", dlp::to_string(g)},
                      {"file", nullptr},
                      {"work", meter.used()},
                      {"outcome", "budget_exhausted"}});
        }
        std::cerr << "pqrl dlog: budget of " << budget
                  << " group operations exhausted while precomputing\n";
        std::exit(3);
      }
      built->save(o->precompute);
      const auto& cost = built->cost();
      if (o->json) {
        print_json({{"p", dlp::to_string(group.p())},
                    {"g", dlp::to_string(g)},
                    {"file", o->precompute},
                    {"work", cost.work},
                    {"seconds", cost.seconds},
                    {"factor_base", cost.factor_base},
                    {"relations", cost.relations},
                    {"known_logs", cost.known_logs},
                    {"outcome", "solved"}});
      } else {
        std::cout << o->precompute << '\n';
      }
      return;
    }
    if (o->x.empty()) throw UsageError("dlog: --x is required (or --precompute FILE)");
    const dlp::BigInt x = dlp::parse_bigint(o->x, "--x");
    std::optional<dlp::IndexCalculusTable> loaded;
    dlp::DlogOptions options;
    options.method = method;
    options.seed = o->seed;
    options.threads = o->threads;
    options.progress = progress;
    if (!o->table.empty()) {
      loaded = dlp::IndexCalculusTable::load(o->table, group, g);
      options.table = &*loaded;
    }
    group.check_element(x, "dlog", "x");
    options.budget = dlog_budget(o->budget, group, g, options, "dlog");
    const dlp::DlogResult result = dlp::solve_dlog(group, g, x, options);
    if (o->json) {
      print_json(
          {{"p", dlp::to_string(group.p())},
           {"g", dlp::to_string(g)},
           {"x", dlp::to_string(x)},
           {"y", result.y ? nlohmann::json(dlp::to_string(*result.y)) : nlohmann::json(nullptr)},
           {"method", std::string(dlp::to_string(method))},
           {"method_used", std::string(dlp::to_string(result.method_used))},
           {"work", result.work},
           {"seconds", result.seconds},
           {"outcome", result.y ? "solved" : "budget_exhausted"}});
    } else if (result.y) {
      std::cout << *result.y << '\n';
    }
    if (!result.y) {
      std::cerr << "pqrl dlog: budget of " << *options.budget
                << " group operations exhausted after " << result.work << "\n";
      std::exit(3);
    }
  });
}

void add_label(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "label",
      "Print f_s(x) = +1 if log_g(x) is in {s, ..., s+(p-3)/2} mod p-1, else -1 (Liu et al.). "
      "Takes a discrete log: without --budget, one whose estimated work exceeds the default "
      "budget is refused at once (exit 2); exit 3 when a budget runs out.");
  struct Options {
    std::string p, g, s, x;
    std::optional<std::uint64_t> budget;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("--p", o->p, "the prime p (decimal)")->required();
  cmd->add_option("--g", o->g, "a generator g of Z_p^*")->required();
  cmd->add_option("--s", o->s, "the concept index s in [0, p-2]")->required();
  cmd->add_option("--x", o->x, "the element x in [1, p-1]")->required();
  add_integer(cmd, "--budget", o->budget,
              "work allowed for the discrete log, in group operations (as in dlog)")
      ->default_str(std::to_string(default_dlog_budget));
  cmd->add_flag("--json", o->json, "print {p, g, s, x, label}");
  cmd->callback([o] {
    const dlp::Concept target(dlp::Group(dlp::parse_bigint(o->p, "--p")),
                              dlp::parse_bigint(o->g, "--g"), dlp::parse_bigint(o->s, "--s"));
    const dlp::BigInt x = dlp::parse_bigint(o->x, "--x");
    target.group().check_element(x, "concept", "x");
    // f_s(x) from the log by the budgeted solver (Concept::label would run unbounded).
    dlp::DlogOptions options;
    options.budget = dlog_budget(o->budget, target.group(), target.g(), options, "label");
    const dlp::DlogResult result = dlp::solve_dlog(target.group(), target.g(), x, options);
    if (!result.y) {
      throw RunFailed(fmt::format("label: budget of {} group operations exhausted after {}",
                                  *options.budget, result.work));
    }
    const int label = target.label_of_log(*result.y);
    if (o->json) {
      print_json({{"p", dlp::to_string(target.group().p())},
                  {"g", dlp::to_string(target.g())},
                  {"s", dlp::to_string(target.s())},
                  {"x", dlp::to_string(x)},
                  {"label", label}});
    } else {
      std::cout << (label > 0 ? "+1" : "-1") << '\n';
    }
  });
}

void add_dlp_commands(CLI::App& app) {
  add_isprime(app);
  add_prime(app);
  add_generator(app);
  add_dlog(app);
  add_label(app);
}

const CommandRegistration registration{10, add_dlp_commands};

}  // namespace

}  // namespace pqrl::cli
