#pragma once
/// \file
/// SimulationOracle: the explicitly named stand-in for the quantum computer.
///
/// A quantum agent evaluates |⟨φ(x)|φ_{s'}⟩|² on a quantum computer; inside the
/// feature map U(x) that requires log_g(x), which a quantum computer obtains with
/// Shor's algorithm in polynomial time and no classical computer is known to. Our
/// simulator cannot run Shor, so the analytic overlap engine reads log_g(x) from this
/// oracle instead, which knows it from
///   (1) the environment's own record of the logs it drew (through
///       envs::SimulationOracleAccess, the only door to that record), or
///   (2) samples drawn by the caller with their logs (dlp::LabelledSample), or
///   (3) the dlp solvers, for small p only (a budget of group operations).
///
/// Only quantum agents are given a SimulationOracle. Classical agents receive a
/// DlpEnv& and DlpObservation values, neither of which carries a log; no classical
/// code path constructs this type. Everything a quantum agent learns through it is
/// what its real circuit would compute; nothing else in the agent uses it.

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "pqrl/dlp/bigint.hpp"
#include "pqrl/dlp/concept.hpp"
#include "pqrl/dlp/group.hpp"
#include "pqrl/envs/dlp/dlp_env.hpp"

namespace pqrl::learners::svm {

/// Where the oracle may look up a log, in this order: environment record, remembered
/// samples, dlp solver (if enabled).
class SimulationOracle {
 public:
  /// An oracle for the public group (p, g) that knows no log yet.
  SimulationOracle(dlp::Group group, dlp::BigInt g);

  /// Reads logs from `env`'s record (which must outlive the oracle). The env's
  /// (p, g) must equal the oracle's, else std::invalid_argument.
  void attach_environment(const envs::DlpEnv& env);
  /// Remembers the log of a sample drawn with its log known.
  void remember(const dlp::LabelledSample& sample);
  /// Lets log() fall back to the dlp solvers, with at most `max_group_operations`
  /// group operations per log (dlp::dlog_with_budget). For small p only.
  void enable_solver(std::uint64_t max_group_operations);

  const dlp::Group& group() const { return group_; }
  const dlp::BigInt& g() const { return g_; }

  /// log_g(x) ∈ [0, p-2], or nullopt when no source knows it (solver over budget).
  std::optional<dlp::BigInt> try_log(const dlp::BigInt& x) const;
  /// log_g(x); throws std::domain_error naming x when no source knows it.
  dlp::BigInt log(const dlp::BigInt& x) const;

 private:
  dlp::Group group_;
  dlp::BigInt g_;
  const envs::DlpEnv* env_ = nullptr;  // non-owning
  std::map<dlp::BigInt, dlp::BigInt> remembered_;
  std::optional<std::uint64_t> solver_budget_;
};

}  // namespace pqrl::learners::svm
