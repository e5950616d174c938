// SPDX-License-Identifier: MIT
#include "ddt/flat_parameters.h"

#include <c10/util/string_utils.h>

#include <stdexcept>
#include <utility>

#include "suites/core/error.h"

namespace osil::ddt {

namespace {

constexpr int64_t kAlignFloats = 16;  // 64 bytes: each tensor starts on a cache line

int64_t aligned(int64_t n) { return (n + kAlignFloats - 1) / kAlignFloats * kAlignFloats; }

std::string state_key(const torch::Tensor& t) { return c10::guts::to_string(t.unsafeGetTensorImpl()); }

// The per-element state tensors of each optimiser, visited pairwise (a and b: states of the same optimiser kind).
template <class Opt>
struct Fields;
template <>
struct Fields<torch::optim::Adam> {
  using State = torch::optim::AdamParamState;
  using Options = torch::optim::AdamOptions;
  template <class F>
  static void each(State& a, State& b, F&& f) {
    f(a.exp_avg(), b.exp_avg());
    f(a.exp_avg_sq(), b.exp_avg_sq());
    f(a.max_exp_avg_sq(), b.max_exp_avg_sq());
  }
};
template <>
struct Fields<torch::optim::RMSprop> {
  using State = torch::optim::RMSpropParamState;
  using Options = torch::optim::RMSpropOptions;
  template <class F>
  static void each(State& a, State& b, F&& f) {
    f(a.square_avg(), b.square_avg());
    f(a.momentum_buffer(), b.momentum_buffer());
    f(a.grad_avg(), b.grad_avg());
  }
};

}  // namespace

FlatParameters::FlatParameters(std::vector<torch::Tensor> params, bool with_grad) : params_(std::move(params)) {
  torch::NoGradGuard guard;
  int64_t n = 0;
  for (const torch::Tensor& p : params_) {
    if (p.scalar_type() != torch::kFloat || !p.device().is_cpu())
      throw std::logic_error("FlatParameters: float CPU parameters only");
    offsets_.push_back(n);
    n += aligned(p.numel());
  }
  // Padding stays zero: its gradient is zero, so an optimiser step leaves it zero (and weight decay of zero is zero).
  data_ = torch::zeros({n});
  if (with_grad) {
    grad_ = torch::zeros({n});
    data_.mutable_grad() = grad_;
  }
  for (size_t i = 0; i < params_.size(); ++i) {
    torch::Tensor& p = params_[i];
    if (with_grad) p.mutable_grad() = grad_.narrow(0, offsets_[i], p.numel()).view(p.sizes());
  }
  rebind();
}

void FlatParameters::rebind() {
  torch::NoGradGuard guard;
  for (size_t i = 0; i < params_.size(); ++i) {
    torch::Tensor& p = params_[i];
    torch::Tensor slot = data_.narrow(0, offsets_[i], p.numel()).view(p.sizes());
    if (p.data_ptr() != slot.data_ptr()) {
      slot.copy_(p);
      p.set_data(slot);
    }
  }
}

void FlatParameters::check_bound() const {
  for (size_t i = 0; i < params_.size(); ++i)
    if (params_[i].data_ptr() != static_cast<const float*>(data_.data_ptr()) + offsets_[i] ||
        (grad_.defined() && params_[i].grad().data_ptr() != static_cast<const float*>(grad_.data_ptr()) + offsets_[i]))
      throw std::logic_error("FlatParameters: parameter " + std::to_string(i) +
                             " no longer lives in its buffer (loaded without rebind()?)");
}

void soft_update(FlatParameters& target, const FlatParameters& source, double tau) {
  if (target.data().numel() != source.data().numel() || target.params().size() != source.params().size())
    throw std::logic_error("soft_update: the two buffers' layouts differ");
  target.check_bound();
  source.check_bound();
  torch::NoGradGuard guard;
  target.data().mul_(1.0 - tau).add_(source.data(), tau);
}

// The optimiser `Opt` (torch::optim::Adam or RMSprop) stepping a FlatParameters buffer.
template <class Opt>
class FlatOptimizer final : public Opt {
 public:
  using State = typename Fields<Opt>::State;
  using Options = typename Fields<Opt>::Options;

  FlatOptimizer(FlatParameters& flat, const Options& options)
      : Opt(std::vector<torch::Tensor>{flat.data()}, options), flat_(flat), options_(options) {}

  torch::Tensor step(torch::optim::Optimizer::LossClosure closure = nullptr) override {
    flat_.check_bound();
    return Opt::step(std::move(closure));
  }

  // Saved as `Opt` over the module's parameters: one state per tensor, sliced from the flat state.
  void save(torch::serialize::OutputArchive& archive) const override {
    Opt per(flat_.params(), options_);
    const auto it = this->state().find(state_key(flat_.data()));
    if (it != this->state().end()) {
      auto& whole = static_cast<State&>(*it->second);
      for (size_t i = 0; i < flat_.params().size(); ++i) {
        const torch::Tensor& p = flat_.params()[i];
        auto one = std::make_unique<State>();
        one->step(whole.step());
        Fields<Opt>::each(whole, *one, [&](torch::Tensor& from, torch::Tensor& to) {
          if (from.defined()) to = from.narrow(0, flat_.offset(i), p.numel()).view(p.sizes()).clone();
        });
        per.state()[state_key(p)] = std::move(one);
      }
    }
    per.save(archive);
  }

  // Loads the per-tensor format and packs it into the flat state. The tensors with a state must have stepped equally
  // often (one bias correction for the buffer; this optimiser's own files always have). A tensor without one never
  // had a gradient, so its moments are zero whatever the count, as they stay here while its gradient is zero.
  void load(torch::serialize::InputArchive& archive) override {
    Opt per(flat_.params(), options_);
    per.load(archive);
    this->state().clear();
    auto whole = std::make_unique<State>();
    bool any = false;
    for (size_t i = 0; i < flat_.params().size(); ++i) {
      const torch::Tensor& p = flat_.params()[i];
      const auto it = per.state().find(state_key(p));
      if (it == per.state().end()) continue;
      auto& one = static_cast<State&>(*it->second);
      if (any && one.step() != whole->step())
        throw InputError("optimiser state: its tensors stepped " + std::to_string(whole->step()) + " and " +
                         std::to_string(one.step()) + " times; a flat buffer needs one count");
      whole->step(one.step());
      any = true;
      Fields<Opt>::each(one, *whole, [&](torch::Tensor& from, torch::Tensor& to) {
        if (!from.defined()) return;
        if (from.sizes() != p.sizes())
          throw InputError("optimiser state: a tensor's shape does not match its parameter");
        if (!to.defined()) to = torch::zeros_like(flat_.data());
        to.narrow(0, flat_.offset(i), p.numel()).view(p.sizes()).copy_(from);
      });
    }
    if (any) this->state()[state_key(flat_.data())] = std::move(whole);
    this->param_groups()[0].set_options(per.param_groups()[0].options().clone());
  }

 private:
  FlatParameters& flat_;
  Options options_;
};

std::unique_ptr<torch::optim::Optimizer> make_flat_optimizer(FlatParameters& flat, const std::string& optimizer,
                                                             double lr, double weight_decay) {
  if (optimizer == "adam")
    return std::make_unique<FlatOptimizer<torch::optim::Adam>>(
        flat, torch::optim::AdamOptions(lr).weight_decay(weight_decay));
  if (optimizer == "rmsprop")
    return std::make_unique<FlatOptimizer<torch::optim::RMSprop>>(
        flat, torch::optim::RMSpropOptions(lr).weight_decay(weight_decay));
  throw InputError("unknown optimizer '" + optimizer + "'; expected adam or rmsprop");
}

}  // namespace osil::ddt
