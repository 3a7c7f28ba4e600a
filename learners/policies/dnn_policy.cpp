#include "pqrl/learners/policies/dnn_policy.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace pqrl::learners::policies {

Activation parse_activation(std::string_view name) {
  if (name == "relu") return Activation::relu;
  if (name == "tanh") return Activation::tanh;
  throw std::invalid_argument(
      fmt::format("parse_activation: unknown activation '{}' (relu or tanh)", name));
}

std::string to_string(Activation activation) {
  return activation == Activation::relu ? "relu" : "tanh";
}

namespace {

void check_beta(double beta, const char* where) {
  if (!(beta > 0.0) || !std::isfinite(beta)) {
    throw std::invalid_argument(
        fmt::format("{}: beta {} must be positive and finite", where, beta));
  }
}

void check_config(const DnnConfig& c) {
  constexpr const char* where = "DNN policy";
  if (c.input_dim < 1)
    throw std::invalid_argument(
        fmt::format("{}: input_dim {} must be at least 1", where, c.input_dim));
  for (int h : c.hidden) {
    if (h < 1)
      throw std::invalid_argument(fmt::format("{}: hidden width {} must be at least 1", where, h));
    if (h > max_hidden_width) {
      throw std::invalid_argument(
          fmt::format("{}: hidden width {} above the limit {}", where, h, max_hidden_width));
    }
  }
  if (c.hidden.size() > static_cast<std::size_t>(max_hidden_layers)) {
    throw std::invalid_argument(fmt::format("{}: {} hidden layers, above the limit {}", where,
                                            c.hidden.size(), max_hidden_layers));
  }
  if (c.num_actions < 2) {
    throw std::invalid_argument(
        fmt::format("{}: num_actions {} must be at least 2", where, c.num_actions));
  }
  check_beta(c.beta, where);
}

}  // namespace

Eigen::Index dnn_num_parameters(const DnnConfig& config) {
  Eigen::Index in = config.input_dim;
  Eigen::Index total = 0;
  for (int h : config.hidden) {
    total += (in + 1) * h;
    in = h;
  }
  return total + (in + 1) * config.num_actions;
}

DnnPolicy::DnnPolicy(DnnConfig config, Rng& rng) : config_(std::move(config)), beta_(config_.beta) {
  check_config(config_);
  widths_.push_back(config_.input_dim);
  for (int h : config_.hidden) widths_.push_back(h);
  widths_.push_back(config_.num_actions);
  parameters_.resize(dnn_num_parameters(config_));
  Eigen::Index offset = 0;
  for (std::size_t l = 1; l < widths_.size(); ++l) {
    const Eigen::Index in = widths_[l - 1];
    const Eigen::Index out = widths_[l];
    offsets_.push_back(offset);
    const double limit = std::sqrt(6.0 / static_cast<double>(in + out));
    for (Eigen::Index k = 0; k < in * out; ++k)
      parameters_[offset + k] = uniform(rng, -limit, limit);
    parameters_.segment(offset + in * out, out).setZero();
    offset += (in + 1) * out;
    pre_.emplace_back(out);
    act_.emplace_back(out);
  }
  Eigen::Index widest = 0;
  for (Eigen::Index w : widths_) widest = std::max(widest, w);
  delta_.resize(widest);
  next_delta_.resize(widest);
  probs_.resize(config_.num_actions);
}

std::vector<ParameterGroup> DnnPolicy::parameter_groups() const {
  return {ParameterGroup{"weights", 0, parameters_.size()}};
}

void DnnPolicy::set_parameters(const Eigen::VectorXd& parameters) {
  if (parameters.size() != parameters_.size()) {
    throw std::invalid_argument(fmt::format("DNN policy: {} parameters, expected {}",
                                            parameters.size(), parameters_.size()));
  }
  parameters_ = parameters;
}

void DnnPolicy::set_beta(double beta) {
  check_beta(beta, "DNN policy");
  beta_ = beta;
}

void DnnPolicy::check_input(const Eigen::VectorXd& s, const char* where) const {
  if (s.size() != config_.input_dim) {
    throw std::invalid_argument(
        fmt::format("DNN policy: input of length {}, expected {}", s.size(), config_.input_dim));
  }
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (!std::isfinite(s[i])) {
      throw std::invalid_argument(
          fmt::format("DNN policy: input[{}] = {} is not a finite number", i, s[i]));
    }
  }
}

void DnnPolicy::forward(const Eigen::VectorXd& s) {
  const std::size_t layers = offsets_.size();
  for (std::size_t l = 0; l < layers; ++l) {
    const Eigen::Index in = widths_[l];
    const Eigen::Index out = widths_[l + 1];
    const Eigen::Map<const Eigen::MatrixXd> w(parameters_.data() + offsets_[l], out, in);
    const auto b = parameters_.segment(offsets_[l] + in * out, out);
    if (l == 0) {
      pre_[l].noalias() = w * s;
    } else {
      pre_[l].noalias() = w * act_[l - 1];
    }
    pre_[l] += b;
    if (l + 1 < layers) {
      if (config_.activation == Activation::relu) {
        act_[l] = pre_[l].cwiseMax(0.0);
      } else {
        act_[l] = pre_[l].array().tanh().matrix();
      }
    }
  }
  // Softmax of β·z, shifted by the maximum so no exponent overflows.
  const Eigen::VectorXd& z = pre_.back();
  const double top = beta_ * z.maxCoeff();
  for (Eigen::Index a = 0; a < probs_.size(); ++a) probs_[a] = std::exp(beta_ * z[a] - top);
  probs_ /= probs_.sum();
}

void DnnPolicy::probabilities(const Eigen::VectorXd& s, Eigen::VectorXd& probabilities) {
  check_input(s, "probabilities");
  forward(s);
  probabilities = probs_;
}

Eigen::VectorXd DnnPolicy::logits(const Eigen::VectorXd& s) {
  check_input(s, "logits");
  forward(s);
  return pre_.back();
}

double DnnPolicy::grad_log_prob(const Eigen::VectorXd& s, int action, Eigen::VectorXd& gradient) {
  check_input(s, "grad_log_prob");
  if (action < 0 || action >= config_.num_actions) {
    throw std::out_of_range(
        fmt::format("DNN policy: action {} outside [0, {})", action, config_.num_actions));
  }
  forward(s);
  const Eigen::VectorXd& z = pre_.back();
  // log π(a) = β z_a − logsumexp(β z), computed with the same shift as forward().
  const double top = beta_ * z.maxCoeff();
  double sum = 0.0;
  for (Eigen::Index b = 0; b < z.size(); ++b) sum += std::exp(beta_ * z[b] - top);
  const double log_prob = beta_ * z[action] - top - std::log(sum);

  gradient.resize(parameters_.size());
  // ∂ log π(a) / ∂z = β (e_a − π); then ordinary backpropagation.
  const Eigen::Index actions = config_.num_actions;
  delta_.head(actions) = -beta_ * probs_;
  delta_[action] += beta_;
  for (std::size_t l = offsets_.size(); l-- > 0;) {
    const Eigen::Index in = widths_[l];
    const Eigen::Index out = widths_[l + 1];
    const auto d = delta_.head(out);
    Eigen::Map<Eigen::MatrixXd> gw(gradient.data() + offsets_[l], out, in);
    if (l == 0) {
      gw.noalias() = d * s.transpose();
    } else {
      gw.noalias() = d * act_[l - 1].transpose();
    }
    gradient.segment(offsets_[l] + in * out, out) = d;
    if (l == 0) break;
    const Eigen::Map<const Eigen::MatrixXd> w(parameters_.data() + offsets_[l], out, in);
    auto nd = next_delta_.head(in);
    nd.noalias() = w.transpose() * d;
    const Eigen::VectorXd& z_prev = pre_[l - 1];
    if (config_.activation == Activation::relu) {
      for (Eigen::Index i = 0; i < in; ++i) nd[i] = z_prev[i] > 0.0 ? nd[i] : 0.0;
    } else {
      for (Eigen::Index i = 0; i < in; ++i) {
        const double t = act_[l - 1][i];
        nd[i] *= 1.0 - t * t;
      }
    }
    delta_.head(in) = nd;
  }
  return log_prob;
}

std::unique_ptr<Policy> DnnPolicy::clone() const { return std::make_unique<DnnPolicy>(*this); }

}  // namespace pqrl::learners::policies
