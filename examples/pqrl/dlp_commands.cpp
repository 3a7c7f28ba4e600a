// dlp command group: isprime, prime, generator, dlog, label. A thin layer over
// dlp/: parse decimal integers of any size, call the library, print the value
// (or one JSON object with --json; big integers as decimal strings).
#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "examples/pqrl/cli.hpp"
#include "pqrl/dlp/bigint.hpp"
#include "pqrl/dlp/concept.hpp"
#include "pqrl/dlp/dlog.hpp"
#include "pqrl/dlp/factorization.hpp"
#include "pqrl/dlp/group.hpp"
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

void add_generator(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "generator", "Print the smallest (or a random) generator of Z_p^*; factors p-1 itself");
  struct Options {
    std::string p;
    bool random = false;
    std::uint64_t seed = 0;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("--p", o->p, "the prime p (decimal)")->required();
  auto* random =
      cmd->add_flag("--random", o->random, "a uniformly random generator instead of the smallest");
  add_integer(cmd, "--seed", o->seed, "seed for --random")->capture_default_str()->needs(random);
  cmd->add_flag("--json", o->json, "print {p, g, random, seed}");
  cmd->callback([o] {
    const dlp::Group group(dlp::parse_bigint(o->p, "--p"));
    dlp::BigInt g;
    if (o->random) {
      Rng rng(o->seed);
      g = group.random_generator(rng);
    } else {
      g = group.smallest_generator();
    }
    if (o->json) {
      nlohmann::json out{
          {"p", dlp::to_string(group.p())}, {"g", dlp::to_string(g)}, {"random", o->random}};
      if (o->random) out["seed"] = o->seed;
      print_json(out);
    } else {
      std::cout << g << '\n';
    }
  });
}

void add_dlog(CLI::App& app) {
  auto* cmd = app.add_subcommand("dlog", "Print y in [0, p-2] with g^y = x mod p");
  struct Options {
    std::string p, g, x;
    std::string method = "auto";
    std::uint64_t seed = 0;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("--p", o->p, "the prime p (decimal)")->required();
  cmd->add_option("--g", o->g, "the base g in [1, p-1]")->required();
  cmd->add_option("--x", o->x, "the element x in [1, p-1]")->required();
  cmd->add_option("--method", o->method, "auto, bsgs, rho or pohlig-hellman (default auto)");
  add_integer(cmd, "--seed", o->seed,
              "seed of rho's random walks (the answer does not depend on it)")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print {p, g, x, y, method}");
  cmd->callback([o] {
    const dlp::DlogMethod method = dlp::parse_dlog_method(o->method);
    const dlp::Group group(dlp::parse_bigint(o->p, "--p"));
    const dlp::BigInt g = dlp::parse_bigint(o->g, "--g");
    const dlp::BigInt x = dlp::parse_bigint(o->x, "--x");
    const dlp::BigInt y = dlp::dlog(group, g, x, method, o->seed);
    if (o->json) {
      print_json({{"p", dlp::to_string(group.p())},
                  {"g", dlp::to_string(g)},
                  {"x", dlp::to_string(x)},
                  {"y", dlp::to_string(y)},
                  {"method", std::string(dlp::to_string(method))}});
    } else {
      std::cout << y << '\n';
    }
  });
}

void add_label(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "label",
      "Print f_s(x) = +1 if log_g(x) is in {s, ..., s+(p-3)/2} mod p-1, else -1 (Liu et al.)");
  struct Options {
    std::string p, g, s, x;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("--p", o->p, "the prime p (decimal)")->required();
  cmd->add_option("--g", o->g, "a generator g of Z_p^*")->required();
  cmd->add_option("--s", o->s, "the concept index s in [0, p-2]")->required();
  cmd->add_option("--x", o->x, "the element x in [1, p-1]")->required();
  cmd->add_flag("--json", o->json, "print {p, g, s, x, label}");
  cmd->callback([o] {
    const dlp::Concept target(dlp::Group(dlp::parse_bigint(o->p, "--p")),
                              dlp::parse_bigint(o->g, "--g"), dlp::parse_bigint(o->s, "--s"));
    const dlp::BigInt x = dlp::parse_bigint(o->x, "--x");
    const int label = target.label(x);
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
