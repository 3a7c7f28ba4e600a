#pragma once
/// \file
/// A dense neural-network policy with a softmax output, the classical baseline of the
/// paper (4 hidden layers of 16 units in its SL-PQC and Cliffwalk-PQC comparisons).
/// It implements learners::Policy, so the same REINFORCE trainer drives it and the
/// PQC policies.
///
/// π(a|s) = softmax_β(z(s))_a with z = W_L h_{L-1} + b_L, h_l = f(W_l h_{l-1} + b_l),
/// h_0 = s, f = ReLU or tanh. With no hidden layers it is a linear softmax policy.
///
/// Parameter layout (one group "weights"): for each layer l = 1…L in order, the
/// out_l × in_l matrix W_l column-major (W_l(i, j) at offset_l + j·out_l + i), then
/// the bias b_l (out_l entries).

#include <Eigen/Core>

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "pqrl/core/random.hpp"
#include "pqrl/learners/policy.hpp"

namespace pqrl::learners::policies {

/// Nonlinearity of the hidden layers.
enum class Activation { relu, tanh };

/// "relu" or "tanh"; throws std::invalid_argument naming any other text.
Activation parse_activation(std::string_view name);
/// "relu" or "tanh".
std::string to_string(Activation activation);

/// The widest hidden layer accepted: 4,096 units (256 times the paper's 16) is a
/// 16-million-weight layer, about 128 MiB per copy; wider is almost surely a typo.
constexpr int max_hidden_width = 4096;
/// The most hidden layers accepted (the paper uses 4).
constexpr int max_hidden_layers = 32;

/// Shape of a DnnPolicy.
struct DnnConfig {
  /// Length of the input s (≥ 1).
  Eigen::Index input_dim = 1;
  /// Units of each hidden layer, input side first (each in [1, max_hidden_width], at
  /// most max_hidden_layers layers; may be empty).
  std::vector<int> hidden = {16, 16, 16, 16};
  /// Number of actions (≥ 2).
  int num_actions = 2;
  /// Hidden-layer nonlinearity.
  Activation activation = Activation::relu;
  /// Initial inverse temperature of the softmax (> 0).
  double beta = 1.0;
};

/// Number of parameters of a network of this shape: Σ_l (in_l + 1)·out_l.
Eigen::Index dnn_num_parameters(const DnnConfig& config);

/// Dense softmax policy; see the file comment for the maths and parameter layout.
class DnnPolicy final : public Policy {
 public:
  /// Glorot-uniform weights (U[±√(6/(in+out))], Keras' default) drawn from `rng`
  /// layer by layer in the parameter layout order, zero biases. Throws
  /// std::invalid_argument for a bad shape (input_dim < 1, a hidden width outside
  /// [1, max_hidden_width], more than max_hidden_layers layers,
  /// num_actions < 2, beta ≤ 0 or not finite).
  DnnPolicy(DnnConfig config, Rng& rng);

  int num_actions() const override { return config_.num_actions; }
  Eigen::Index input_dim() const override { return config_.input_dim; }
  Eigen::Index num_parameters() const override { return parameters_.size(); }
  /// One group, "weights", covering every parameter.
  std::vector<ParameterGroup> parameter_groups() const override;
  const Eigen::VectorXd& parameters() const override { return parameters_; }
  void set_parameters(const Eigen::VectorXd& parameters) override;

  void probabilities(const Eigen::VectorXd& s, Eigen::VectorXd& probabilities) override;
  double grad_log_prob(const Eigen::VectorXd& s, int action, Eigen::VectorXd& gradient) override;

  bool has_beta() const override { return true; }
  double beta() const override { return beta_; }
  /// Throws std::invalid_argument unless beta > 0 and finite.
  void set_beta(double beta) override;

  std::unique_ptr<Policy> clone() const override;

  /// The network's output z(s) before the softmax (length num_actions()).
  /// Throws std::invalid_argument when s has the wrong length.
  Eigen::VectorXd logits(const Eigen::VectorXd& s);

  /// The shape this policy was built with (beta as at construction).
  const DnnConfig& config() const { return config_; }

 private:
  void check_input(const Eigen::VectorXd& s, const char* where) const;
  /// Forward pass into the workspaces: z in pre_.back(), π in probs_.
  void forward(const Eigen::VectorXd& s);

  DnnConfig config_;
  std::vector<Eigen::Index> widths_;   // input, hidden..., actions
  std::vector<Eigen::Index> offsets_;  // start of W_l in parameters_, per layer
  Eigen::VectorXd parameters_;
  double beta_;
  // Workspaces, sized once: pre-activations and activations per layer, deltas.
  std::vector<Eigen::VectorXd> pre_;
  std::vector<Eigen::VectorXd> act_;
  Eigen::VectorXd delta_;
  Eigen::VectorXd next_delta_;
  Eigen::VectorXd probs_;
};

}  // namespace pqrl::learners::policies
