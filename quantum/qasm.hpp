#pragma once
/// \file
/// Circuits that leave pqrl: a Circuit as OpenQASM 2.0 or OpenQASM 3 text, with its
/// angles bound to numbers (parameters and input given) or, in OpenQASM 3, unbound with
/// every parameter and input component an `input float[64]` of its own name.
///
/// Conventions, also written into every file's header so the text stands alone:
/// - register `q[i]` is pqrl's qubit i; pqrl's amplitude index has qubit 0 as its most
///   significant bit (Cirq order; Qiskit prints q[0] as the least significant bit);
/// - rx, ry, rz(θ) = exp(−iθP/2) (stdgates.inc; qelib1.inc's rz is u1 = diag(1, e^{iθ}),
///   the same up to a global phase, which OpenQASM 2 does not track); the two-qubit
///   rotation is a gate defined in the file, `pqrl_rzz(θ) a, b { cx a, b; rz(θ) b; cx a, b; }`
///   = exp(−iθ Z⊗Z/2), so neither version needs a non-standard include;
/// - cnot is cx (control first); bound angles print with 17 significant digits, so a
///   reader gets pqrl's doubles back bit for bit;
/// - the file ends with a measurement of every qubit into a classical register, which a
///   device needs and a state-vector reader may skip.

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "pqrl/quantum/circuit.hpp"

namespace pqrl::quantum {

/// The two OpenQASM versions written.
enum class QasmVersion { qasm2, qasm3 };

/// "qasm2" or "qasm3"; throws std::invalid_argument naming the text otherwise.
QasmVersion parse_qasm_version(std::string_view name);

/// The circuit with every angle a number: a constant, p[k] or p[k]·s[j] evaluated for the
/// given `parameters` (at least circuit.num_parameters() values) and `input` (at least
/// circuit.input_dim()). `comment` lines (e.g. the model and the input) go into the header
/// as `//` lines. Throws std::invalid_argument for too few or non-finite values, naming
/// the entry.
std::string to_qasm(const Circuit& circuit, std::span<const double> parameters,
                    std::span<const double> input, QasmVersion version,
                    const std::vector<std::string>& comment = {});

/// OpenQASM 3 with the angles left as expressions of named inputs: `input float[64] NAME;`
/// for each parameter the circuit reads (named `parameter_names[k]`, or `p_k` where that
/// list is shorter) and each input component (`s_j`). Names must be OpenQASM identifiers
/// ([A-Za-z_][A-Za-z0-9_]*), distinct, and not a keyword or gate name used in the file;
/// throws std::invalid_argument naming the bad one.
std::string to_qasm3_unbound(const Circuit& circuit,
                             const std::vector<std::string>& parameter_names = {},
                             const std::vector<std::string>& comment = {});

}  // namespace pqrl::quantum
