// SPDX-License-Identifier: MIT
// A module's parameters, and their gradients, as views into one flat buffer, and the optimisers that step it.
//
// LibTorch's Adam issues ~8 small kernels per parameter tensor; DDT's actor and twin critics hold ~120 tensors, so a
// quick update spent ~2.3 ms of ~27 ms in the optimiser and the Polyak update alone. On one flat buffer each of
// those operations is one kernel. Every operation involved is element-wise, and LibTorch's vectorised and scalar
// paths give the same bits on this kernel set, so the weights of a training are unchanged to the bit (the golden
// hashes check it). Checkpoints keep the per-tensor optimiser format: files written before the flat buffers resume.
#pragma once

#include <torch/torch.h>

#include <memory>
#include <string>
#include <vector>

namespace osil::ddt {

class FlatParameters {
 public:
  FlatParameters() = default;
  /// Moves `params` (their current values) into one buffer, each tensor starting on a 64-byte boundary, and, when
  /// `with_grad`, gives each a gradient that is a view into a second buffer (zeros until the first backward).
  FlatParameters(std::vector<torch::Tensor> params, bool with_grad);

  /// The buffer (the optimiser's only parameter; its `grad()` is the gradient buffer).
  const torch::Tensor& data() const { return data_; }
  const std::vector<torch::Tensor>& params() const { return params_; }
  int64_t offset(size_t i) const { return offsets_[i]; }

  /// Copies every parameter's current value into the buffer and points it back there. torch::load gives each
  /// parameter its own storage, so call this after loading weights into the module.
  void rebind();
  /// Throws std::logic_error unless every parameter still lives in the buffer (a load without rebind()).
  void check_bound() const;

 private:
  std::vector<torch::Tensor> params_;
  std::vector<int64_t> offsets_;
  torch::Tensor data_, grad_;
};

/// target := (1 - tau) target + tau source, on two buffers of the same layout.
void soft_update(FlatParameters& target, const FlatParameters& source, double tau);

/// `optimizer` (adam or rmsprop) at lr with weight decay, stepping a flat buffer. It saves and loads the per-tensor
/// format of LibTorch's optimiser over the module's own parameters, so checkpoints are interchangeable with it.
std::unique_ptr<torch::optim::Optimizer> make_flat_optimizer(FlatParameters& flat, const std::string& optimizer,
                                                             double lr, double weight_decay);

}  // namespace osil::ddt
