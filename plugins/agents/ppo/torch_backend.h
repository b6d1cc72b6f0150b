// The libtorch side of the agent, behind a torch-free header: the flat parameter tensor that
// both backends read and write, and the straightforward autograd path (backend=torch).
// torch_backend.cc is the plugin's only translation unit that includes <torch/torch.h>.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "loss.h"
#include "net.h"

namespace spotter::agents::ppo {

/// Every parameter in one contiguous float32 torch tensor (and the gradient in another), laid
/// out by a NetLayout. The Eigen backend maps params() and grads(); the torch backend runs
/// autograd on views of the same tensor.
class TorchNet {
 public:
  explicit TorchNet(const NetLayout& layout);
  ~TorchNet();
  TorchNet(const TorchNet&) = delete;
  TorchNet& operator=(const TorchNet&) = delete;

  /// The parameter tensor's memory (layout.size floats).
  float* params();
  /// The gradient tensor's memory (layout.size floats).
  float* grads();

  /// Forward pass with autograd off, through torch ops, on the columns of `obs`: the actor's
  /// outputs (A x B) and V(s) for each, each only if asked for.
  void Forward(const Eigen::Ref<const Eigen::MatrixXf>& obs, Eigen::MatrixXf* actor_out,
               Eigen::VectorXf* values);

  /// The minibatch loss of loss.h built from torch ops; loss.backward() writes its gradient into
  /// grads().
  LossStats Gradient(const Minibatch& batch, const LossConfig& config);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// torch::set_num_threads(threads), and OpenBLAS (when it is the BLAS) to one thread: the
/// matrices here are far too small to gain from more, and lose a lot under contention.
void SetThreads(int threads);

}  // namespace spotter::agents::ppo
