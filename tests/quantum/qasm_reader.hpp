#pragma once
// Independent truth for the OpenQASM export: a small reader of the OpenQASM 2/3 subset a
// circuit file may hold (registers, input declarations, gate definitions, gate calls with
// real-valued angle expressions, measurement), simulated on a dense state vector with the
// gates' matrices written from the OpenQASM specifications (rx(t) = u3(t, -pi/2, pi/2),
// ry(t) = u3(t, 0, 0), rz(t) = exp(-i t Z/2) as in stdgates.inc; user gates expanded by
// substitution). It shares nothing with pqrl's Circuit, kernels or exporter.
#include <array>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace pqrl::testing {

class QasmReader {
 public:
  using cd = std::complex<double>;

  // Values of `input float[64] NAME;` declarations (unbound files).
  std::map<std::string, double> bindings;

  // Reads `text` and returns the final state; index bit (n-1-i) is q[i] (the file's
  // stated order). Throws std::runtime_error on anything outside the subset.
  std::vector<cd> run(const std::string& text) {
    std::string clean;
    std::istringstream lines(text);
    std::string line;
    while (std::getline(lines, line)) {
      const auto comment = line.find("//");
      clean += (comment == std::string::npos ? line : line.substr(0, comment)) + "\n";
    }
    std::size_t pos = 0;
    while (true) {
      const std::string s = next_statement(clean, pos);
      if (s.empty()) break;
      statement(s);
    }
    if (state_.empty()) throw std::runtime_error("no quantum register");
    return state_;
  }

  int num_qubits() const { return n_; }
  std::vector<double> angles_seen;  // every evaluated gate angle, in call order (top level)

 private:
  struct GateDef {
    std::vector<std::string> params, args;
    std::vector<std::string> body;  // statements
  };
  std::map<std::string, GateDef> gates_;
  int n_ = 0;
  std::vector<cd> state_;

  static std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\n\r");
    if (b == std::string::npos) return "";
    const auto e = s.find_last_not_of(" \t\n\r");
    return s.substr(b, e - b + 1);
  }

  // Next statement ending in ';' at top level, or a whole `gate ... { ... }` block.
  static std::string next_statement(const std::string& text, std::size_t& pos) {
    std::string out;
    while (pos < text.size()) {
      const char c = text[pos++];
      out += c;
      if (c == '{') {
        const auto close = text.find('}', pos);
        if (close == std::string::npos) throw std::runtime_error("unclosed gate body");
        out += text.substr(pos, close - pos + 1);
        pos = close + 1;
        return trim(out);
      }
      if (c == ';') return trim(out);
    }
    if (!trim(out).empty()) throw std::runtime_error("statement without ';': " + trim(out));
    return "";
  }

  static std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::string cur;
    for (char c : s) {
      if (c == sep) {
        out.push_back(trim(cur));
        cur.clear();
      } else {
        cur += c;
      }
    }
    if (!trim(cur).empty()) out.push_back(trim(cur));
    return out;
  }

  static int register_size(const std::string& s, const std::string& open) {
    const auto a = s.find(open), b = s.find(']');
    return std::stoi(s.substr(a + 1, b - a - 1));
  }

  void allocate(int n) {
    n_ = n;
    state_.assign(std::size_t{1} << n, cd(0.0, 0.0));
    state_[0] = 1.0;
  }

  void statement(std::string s) {
    if (s.rfind("OPENQASM", 0) == 0 || s.rfind("include", 0) == 0) return;
    if (s.rfind("qreg", 0) == 0) return allocate(register_size(s, "["));
    if (s.rfind("qubit[", 0) == 0) return allocate(register_size(s, "["));
    if (s.rfind("creg", 0) == 0 || s.rfind("bit[", 0) == 0) return;
    if (s.rfind("measure", 0) == 0 || s.find("= measure") != std::string::npos) return;
    if (s.rfind("input float[64]", 0) == 0) {
      const std::string name = trim(s.substr(15, s.size() - 16));
      if (bindings.count(name) == 0) throw std::runtime_error("unbound input " + name);
      return;
    }
    if (s.rfind("gate ", 0) == 0) return define(s);
    s.pop_back();  // ';'
    call(s, {}, {}, true);
  }

  void define(const std::string& s) {
    const auto open = s.find('{');
    std::string head = trim(s.substr(5, open - 5));
    GateDef def;
    std::string name;
    const auto paren = head.find('(');
    if (paren != std::string::npos) {
      const auto close = head.find(')');
      name = trim(head.substr(0, paren));
      def.params = split(head.substr(paren + 1, close - paren - 1), ',');
      def.args = split(head.substr(close + 1), ',');
    } else {
      const auto space = head.find(' ');
      name = head.substr(0, space);
      def.args = split(head.substr(space + 1), ',');
    }
    const std::string body = s.substr(open + 1, s.rfind('}') - open - 1);
    for (auto& st : split(body, ';')) def.body.push_back(st);
    gates_[name] = def;
  }

  double evaluate(const std::string& expr, const std::map<std::string, double>& local) const {
    double value = 1.0;
    for (const auto& factor : split(expr, '*')) {
      char* end = nullptr;
      const double number = std::strtod(factor.c_str(), &end);
      if (end != factor.c_str() && *end == '\0') {
        value *= number;
      } else if (local.count(factor)) {
        value *= local.at(factor);
      } else if (bindings.count(factor)) {
        value *= bindings.at(factor);
      } else {
        throw std::runtime_error("unknown name in angle: " + factor);
      }
    }
    return value;
  }

  // `name[(angle)] arg, arg` with args either q[i] (top level) or gate-local names.
  void call(const std::string& s, const std::map<std::string, double>& local_params,
            const std::map<std::string, int>& local_qubits, bool top) {
    std::string name, rest;
    double angle = 0.0;
    const auto paren = s.find('(');
    const auto space = s.find(' ');
    if (paren != std::string::npos && paren < space) {
      const auto close = s.find(')');
      name = trim(s.substr(0, paren));
      angle = evaluate(trim(s.substr(paren + 1, close - paren - 1)), local_params);
      if (top) angles_seen.push_back(angle);
      rest = s.substr(close + 1);
    } else {
      name = s.substr(0, space);
      rest = s.substr(space + 1);
    }
    std::vector<int> qubits;
    for (const auto& a : split(rest, ',')) {
      if (local_qubits.count(a)) {
        qubits.push_back(local_qubits.at(a));
      } else if (a.rfind("q[", 0) == 0) {
        qubits.push_back(std::stoi(a.substr(2, a.size() - 3)));
      } else {
        throw std::runtime_error("unknown qubit " + a);
      }
    }
    if (gates_.count(name)) {
      const GateDef& def = gates_.at(name);
      std::map<std::string, double> params;
      if (!def.params.empty()) params[def.params[0]] = angle;
      std::map<std::string, int> args;
      for (std::size_t i = 0; i < def.args.size(); ++i) args[def.args[i]] = qubits.at(i);
      for (const auto& st : def.body) call(st, params, args, false);
      return;
    }
    apply_builtin(name, angle, qubits);
  }

  using M2 = std::array<cd, 4>;  // row-major 2×2

  static M2 u3(double t, double phi, double lambda) {
    const cd i(0.0, 1.0);
    return {std::cos(t / 2), -std::exp(i * lambda) * std::sin(t / 2),
            std::exp(i * phi) * std::sin(t / 2), std::exp(i * (phi + lambda)) * std::cos(t / 2)};
  }

  void apply_one(int q, const M2& m) {
    const std::size_t bit = std::size_t{1} << (n_ - 1 - q);
    for (std::size_t k = 0; k < state_.size(); ++k) {
      if (k & bit) continue;
      const cd a0 = state_[k], a1 = state_[k | bit];
      state_[k] = m[0] * a0 + m[1] * a1;
      state_[k | bit] = m[2] * a0 + m[3] * a1;
    }
  }

  void apply_builtin(const std::string& name, double t, const std::vector<int>& q) {
    const double pi = std::acos(-1.0);
    const cd i(0.0, 1.0);
    const double r = 1.0 / std::sqrt(2.0);
    if (name == "h") return apply_one(q.at(0), {r, r, r, -r});
    if (name == "x") return apply_one(q.at(0), {0.0, 1.0, 1.0, 0.0});
    if (name == "y") return apply_one(q.at(0), {0.0, -i, i, 0.0});
    if (name == "z") return apply_one(q.at(0), {1.0, 0.0, 0.0, -1.0});
    if (name == "rx") return apply_one(q.at(0), u3(t, -pi / 2, pi / 2));
    if (name == "ry") return apply_one(q.at(0), u3(t, 0.0, 0.0));
    if (name == "rz")
      return apply_one(q.at(0), {std::exp(-i * (t / 2)), 0.0, 0.0, std::exp(i * (t / 2))});
    if (name == "cx" || name == "cz") {
      const std::size_t c = std::size_t{1} << (n_ - 1 - q.at(0));
      const std::size_t x = std::size_t{1} << (n_ - 1 - q.at(1));
      for (std::size_t k = 0; k < state_.size(); ++k) {
        if (!(k & c)) continue;
        if (name == "cz") {
          if (k & x) state_[k] = -state_[k];
        } else if (!(k & x)) {
          std::swap(state_[k], state_[k | x]);
        }
      }
      return;
    }
    throw std::runtime_error("unknown gate " + name);
  }
};

}  // namespace pqrl::testing
