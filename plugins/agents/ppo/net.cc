#include "net.h"

#include "kernels.h"

#include <Eigen/QR>
#include <cmath>
#include <sstream>

namespace spotter::agents::ppo {
namespace {

Mlp MakeMlp(int inputs, const std::vector<int>& hidden, int outputs, Activation activation,
            std::int64_t& offset) {
  Mlp mlp;
  mlp.activation = activation;
  int in = inputs;
  auto add = [&](int out) {
    Linear layer{in, out, offset, offset + std::int64_t{in} * out};
    offset = layer.bias + out;
    mlp.layers.push_back(layer);
    in = out;
  };
  for (int width : hidden) add(width);
  add(outputs);
  return mlp;
}

/// torch.nn.init.orthogonal_ on a (rows x cols) weight: the Q of the QR decomposition of a
/// standard-normal matrix (transposed first when rows < cols), its columns signed by diag(R),
/// times `gain`; written row-major.
void Orthogonal(int rows, int cols, double gain, Rng& rng, float* out) {
  const bool wide = rows < cols;
  const int m = wide ? cols : rows, n = wide ? rows : cols;
  Eigen::MatrixXd a(m, n);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = rng.Normal();
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(m, n);
  for (int j = 0; j < n; ++j) {
    if (qr.matrixQR()(j, j) < 0) q.col(j) = -q.col(j);
  }
  const Eigen::MatrixXd w = wide ? Eigen::MatrixXd(q.transpose()) : q;  // (rows x cols)
  Eigen::Map<RowMatrixXf>(out, rows, cols) = (gain * w).cast<float>();
}

void InitializeMlp(const Mlp& mlp, double head_gain, Rng& rng, float* params) {
  for (std::size_t i = 0; i < mlp.layers.size(); ++i) {
    const Linear& l = mlp.layers[i];
    const bool head = i + 1 == mlp.layers.size();
    Orthogonal(l.out, l.in, head ? head_gain : std::sqrt(2.0), rng, params + l.weight);
    Eigen::Map<Eigen::VectorXf>(params + l.bias, l.out).setZero();
  }
}

}  // namespace

NetLayout MakeNetLayout(int inputs, int outputs, bool discrete, const std::vector<int>& hidden,
                        Activation activation) {
  NetLayout layout;
  std::int64_t offset = 0;
  layout.discrete = discrete;
  layout.actor = MakeMlp(inputs, hidden, outputs, activation, offset);
  if (!discrete) {
    layout.log_std = offset;
    offset += outputs;
  }
  layout.critic = MakeMlp(inputs, hidden, 1, activation, offset);
  layout.size = offset;
  return layout;
}

void InitializeNet(const NetLayout& layout, double init_log_std, Rng& rng, float* params) {
  InitializeMlp(layout.actor, 0.01, rng, params);
  if (layout.log_std >= 0) {
    Eigen::Map<Eigen::VectorXf>(params + layout.log_std, layout.actor.outputs())
        .setConstant(static_cast<float>(init_log_std));
  }
  InitializeMlp(layout.critic, 1.0, rng, params);
}

void MlpForward(const Mlp& mlp, const float* params, const Eigen::Ref<const Eigen::MatrixXf>& x,
                MlpTrace& trace) {
  const std::size_t hidden = mlp.layers.size() - 1;
  trace.hidden.resize(hidden);
  for (std::size_t i = 0; i <= hidden; ++i) {
    const Linear& l = mlp.layers[i];
    const Eigen::Map<const RowMatrixXf> w(params + l.weight, l.out, l.in);
    const Eigen::Map<const Eigen::VectorXf> b(params + l.bias, l.out);
    Eigen::MatrixXf& z = i < hidden ? trace.hidden[i] : trace.output;
    // z = W h (a BLAS sgemm through Eigen).
    if (i == 0) {
      z.noalias() = w * x;
    } else {
      z.noalias() = w * trace.hidden[i - 1];
    }
    // The bias and the activation in one pass (kernels.h); the head is linear.
    if (i == hidden) {
      z.colwise() += b;
    } else if (mlp.activation == Activation::kTanh) {
      BiasTanh(z.data(), b.data(), z.rows(), z.cols());
    } else {
      BiasRelu(z.data(), b.data(), z.rows(), z.cols());
    }
  }
}

void MlpBackward(const Mlp& mlp, const float* params, const Eigen::Ref<const Eigen::MatrixXf>& x,
                 const MlpTrace& trace, Eigen::MatrixXf& d_output, float* grads,
                 std::vector<Eigen::MatrixXf>& scratch) {
  scratch.resize(2);
  Eigen::MatrixXf* delta = &d_output;  // d loss / d z of the current layer, (out x B)
  for (std::size_t i = mlp.layers.size(); i-- > 0;) {
    const Linear& l = mlp.layers[i];
    // dW = delta h_in^T, db = sum of delta over the batch.
    Eigen::Map<RowMatrixXf> dw(grads + l.weight, l.out, l.in);
    if (i == 0) {
      dw.noalias() = *delta * x.transpose();
    } else {
      dw.noalias() = *delta * trace.hidden[i - 1].transpose();
    }
    Eigen::Map<Eigen::VectorXf>(grads + l.bias, l.out) = delta->rowwise().sum();
    if (i == 0) break;
    // delta_in = (W^T delta) * act'(z_in): tanh' = 1 - h^2, relu' = [h > 0].
    const Eigen::Map<const RowMatrixXf> w(params + l.weight, l.out, l.in);
    Eigen::MatrixXf& next = scratch[i % 2];
    next.noalias() = w.transpose() * *delta;
    const Eigen::MatrixXf& h = trace.hidden[i - 1];
    if (mlp.activation == Activation::kTanh) {
      TanhBackward(next.data(), h.data(), next.size());
    } else {
      ReluBackward(next.data(), h.data(), next.size());
    }
    delta = &next;
  }
}

bool ParseHiddenSizes(const std::string& text, int max_width, std::vector<int>& sizes) {
  sizes.clear();
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto first = item.find_first_not_of(' ');
    const auto last = item.find_last_not_of(' ');
    if (first == std::string::npos) return false;
    item = item.substr(first, last - first + 1);
    if (item.empty() || item.size() > 9 ||
        item.find_first_not_of("0123456789") != std::string::npos)
      return false;
    const int width = std::stoi(item);
    if (width < 1 || width > max_width) return false;
    sizes.push_back(width);
  }
  return !sizes.empty() && text.back() != ',';
}

}  // namespace spotter::agents::ppo
