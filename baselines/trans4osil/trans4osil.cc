// SPDX-License-Identifier: MIT
// Trans4OSIL, top to bottom: the BC batch, the update, the training loop with its checkpoints and learning curve.
//
// What the DDT authors kept of Dasari & Gupta (baselines-spec §3): states instead of images, one demo of the same
// task as the context, which is also the trajectory cloned; DCRL's transformer sized as DDT's; a plain MSE on the
// actions (no inverse-dynamics or point loss, no mixture head); offline. osil-bench adds that it takes DDT's batch,
// demos per batch, optimiser and number of gradient updates at each budget (fair by construction); 0 env steps.
#include "baselines/trans4osil/trans4osil.h"

#include <chrono>
#include <filesystem>
#include <numeric>

#include "ddt/batch.h"
#include "ddt/checkpoint.h"
#include "ddt/curve.h"
#include "ddt/flat_parameters.h"
#include "ddt/torch_file.h"
#include "suites/core/error.h"
#include "suites/core/rng.h"

namespace osil::baselines {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
}  // namespace

using ddt::Actor;
using ddt::DemoTensors;

struct Trans4osilLearner::BcState {
  Actor actor{nullptr};
  ddt::FlatParameters flat;  ///< The actor's parameters in one buffer (ddt/flat_parameters.h).
  std::unique_ptr<torch::optim::Optimizer> opt;
  at::Generator gen;  ///< Dropout masks and (bc_target=sample) the policy noise.
  Rng rng;            ///< Which demos and rows form each batch.
  std::vector<DemoTensors> demos;
  int64_t updates = 0;
  double update_s = 0;
  json curve = json::array();

  BcState(const ddt::DdtConfig& c, uint64_t seed) : gen(at::detail::createCPUGenerator(seed)), rng(seed) {
    torch::manual_seed(seed);  // parameter initialisation
    actor = Actor(c.actor);
    actor->trunk->dropout->generator = &gen;
    flat = ddt::FlatParameters(actor->parameters(), true);
    opt = ddt::make_optimizer(flat, c);
  }
};

Trans4osilLearner::Trans4osilLearner() : DdtLearner(ddt::kTrans4osil) {}
Trans4osilLearner::~Trans4osilLearner() = default;

namespace {

// The BC loss on rows `rows[g]` (step indices) of each demo of `group`: the mean over rows of
// |scale tanh(mu(s_i; demo)) - a_i|^2 (or, bc_target=sample, of a policy sample), the demo its own context.
torch::Tensor bc_loss(Trans4osilLearner::BcState& S, const ddt::DdtConfig& c,
                      const std::vector<const DemoTensors*>& group, const torch::Tensor& rows) {
  const ddt::DemoBatch db = ddt::stack_demos(group);
  const int64_t G = rows.size(0), M = rows.size(1), od = db.states.size(2), ad = db.actions.size(2);
  const torch::Tensor obs = db.states.gather(1, rows.unsqueeze(-1).expand({G, M, od}));
  const torch::Tensor target = db.actions.gather(1, rows.unsqueeze(-1).expand({G, M, ad}));
  const ddt::DemoMemory mem = S.actor->trunk->encode_demo(db.states, db.actions, db.pad);
  const torch::Tensor pred =
      c.bc_sample_target ? S.actor->sample(obs, mem, S.gen).action : S.actor->deterministic(obs, mem);
  return (pred - target).pow(2).sum(-1).mean();
}

// One update: demos_per_batch distinct demos (as ddt's batches), batch / demos_per_batch rows of each, uniform with
// replacement over the demo's steps.
double bc_update(Trans4osilLearner::BcState& S, const ddt::DdtConfig& c) {
  const auto t0 = Clock::now();
  const size_t n = S.demos.size();
  const size_t K = std::min<size_t>(static_cast<size_t>(c.demos_per_batch), n);
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  for (size_t k = 0; k < K; ++k) std::swap(order[k], order[k + S.rng.index(n - k)]);  // partial Fisher-Yates
  const int64_t M = std::max<int64_t>(1, c.batch / static_cast<int64_t>(K));
  std::vector<const DemoTensors*> group;
  torch::Tensor rows = torch::empty({static_cast<int64_t>(K), M}, torch::kLong);
  int64_t* r = rows.data_ptr<int64_t>();
  for (size_t k = 0; k < K; ++k) {
    const DemoTensors& d = S.demos[order[k]];
    group.push_back(&d);
    for (int64_t m = 0; m < M; ++m) *r++ = static_cast<int64_t>(S.rng.index(static_cast<uint64_t>(d.states.size(0))));
  }
  const torch::Tensor loss = bc_loss(S, c, group, rows);
  S.opt->zero_grad();
  loss.backward();
  S.opt->step();
  ++S.updates;
  S.update_s += std::chrono::duration<double>(Clock::now() - t0).count();
  const double value = loss.item<double>();
  if (!std::isfinite(value))
    throw std::runtime_error("trans4osil: non-finite BC loss at update " + std::to_string(S.updates));
  return value;
}

// Resuming needs the same configuration; only the run length may grow.
json comparable(json j) {
  j.erase("env_steps");
  j.erase("updates");
  return j;
}

}  // namespace

void Trans4osilLearner::train(const TrainContext& ctx) {
  const ddt::DdtConfig& c = ddt_config();
  const int64_t od = static_cast<int64_t>(spaces_.observation.dim()), ad = static_cast<int64_t>(spaces_.action.dim());
  if (ctx.seen.empty()) throw InputError("trans4osil needs at least one training demo");
  bc_ = std::make_unique<BcState>(c, ctx.seed);
  BcState& S = *bc_;
  for (const Demo* d : ctx.seen) S.demos.emplace_back(*d, od, ad);
  // DDT's number of gradient updates at the same budget, and no environment step.
  const int64_t total = std::llround(static_cast<double>(c.env_steps) * c.updates_per_step);
  const int64_t curve_every = c.curve_points > 0 ? std::max<int64_t>(1, total / c.curve_points) : 0;

  // Checkpoints: the actor, its optimiser, both random streams, the update count and the curve.
  const std::string ckpt = ctx.checkpoint_dir;
  // A corrupt checkpoint is moved aside and training starts over (ddt/checkpoint.h).
  if (const std::optional<json> state = ddt::checkpoint_to_resume(ckpt)) {
    const json& st = *state;
    if (comparable(st.value("config", json())) != comparable(config()))
      throw InputError("checkpoint '" + ckpt +
                       "' was written with another trans4osil configuration; remove it to "
                       "start over");
    torch::Tensor gen_state;
    try {
      torch::load(S.actor, (fs::path(ckpt) / "actor.pt").string());
      S.flat.rebind();
      torch::load(*S.opt, (fs::path(ckpt) / "actor_opt.pt").string());
      torch::load(gen_state, (fs::path(ckpt) / "generator.pt").string());
      S.gen.set_state(gen_state);
      ddt::rng_from_json(st.at("rng"), S.rng);
      S.updates = st.at("updates").get<int64_t>();
      S.update_s = st.value("update_s", 0.0);
      last_loss_ = st.value("bc_loss", 0.0);
      S.curve = st.at("curve");
    } catch (const std::exception& e) {
      throw InputError("checkpoint '" + ckpt + "' cannot be read (" + std::string(e.what()) +
                       "); remove it to start over");
    }
  }
  const auto save_checkpoint = [&] {
    if (ckpt.empty()) return;
    ddt::write_checkpoint_dir(ckpt, [&](const fs::path& tmp) {
      ddt::save_torch_file(S.actor, (tmp / "actor.pt").string());
      ddt::save_torch_file(*S.opt, (tmp / "actor_opt.pt").string());
      ddt::save_torch_file(S.gen.get_state(), (tmp / "generator.pt").string());
      return json{{"config", config()},    {"updates", S.updates},           {"update_s", S.update_s},
                  {"bc_loss", last_loss_}, {"rng", ddt::rng_to_json(S.rng)}, {"curve", S.curve}};
    });
  };
  // The learning curve: the kit's (seen and val demos, never a test demo), against updates, with the BC loss.
  const auto curve_point = [&] {
    const ddt::CurveScores scores = ddt::curve_success(ctx, S.actor, c.eval_demos, false);
    S.curve.push_back({{"env_steps", 0},
                       {"updates", S.updates},
                       {"seen_success", scores.seen_success},
                       {"val_success", scores.val_success},
                       {"bc_loss", last_loss_},
                       {"update_s", S.update_s}});
    ddt::write_curve_file(ckpt, S.curve);
  };

  auto last_ckpt = Clock::now();
  while (S.updates < total) {
    last_loss_ = bc_update(S, c);
    if (curve_every > 0 && S.updates % curve_every == 0) curve_point();
    if (ctx.progress && S.updates % 100 == 0) {
      char note[96];
      std::snprintf(note, sizeof note, "updates %lld bc-loss %.3g", static_cast<long long>(S.updates), last_loss_);
      ctx.progress->training(double(S.updates) / double(total), note);
    }
    if (std::chrono::duration<double>(Clock::now() - last_ckpt).count() >= c.checkpoint_every_s) {
      save_checkpoint();
      last_ckpt = Clock::now();
    }
  }
  if (c.curve_points > 0 && (S.curve.empty() || S.curve.back().at("updates").get<int64_t>() != S.updates))
    curve_point();
  save_checkpoint();
  Stats stats;
  stats.updates = S.updates;
  stats.update_s = S.update_s;
  stats.last_actor_loss = last_loss_;
  set_trained_actor(S.actor, stats);
}

json Trans4osilLearner::training_summary() const {
  json j = DdtLearner::training_summary();
  j.erase("final_critic_loss");
  j.erase("final_actor_loss");
  j.erase("alpha");
  j.erase("rounds");
  j["final_bc_loss"] = last_loss_;
  return j;
}

void Trans4osilLearner::prepare_synthetic_bc(int n_demos, int length, uint64_t seed) {
  bc_ = std::make_unique<BcState>(ddt_config(), seed);
  const int64_t od = static_cast<int64_t>(spaces_.observation.dim()), ad = static_cast<int64_t>(spaces_.action.dim());
  torch::manual_seed(seed);
  for (int d = 0; d < n_demos; ++d) {
    DemoTensors t;
    t.states = torch::rand({length, od}) * 10 - 5;
    t.actions = torch::rand({length, ad}) * 2 - 1;
    bc_->demos.push_back(t);
  }
}

double Trans4osilLearner::bc_update_once() { return last_loss_ = bc_update(*bc_, ddt_config()); }

double Trans4osilLearner::bc_loss_on_first_demos() {
  torch::NoGradGuard no_grad;
  const ddt::DdtConfig& c = ddt_config();
  std::vector<const DemoTensors*> group;
  int64_t L = 0;
  for (size_t k = 0; k < std::min<size_t>(static_cast<size_t>(c.demos_per_batch), bc_->demos.size()); ++k) {
    group.push_back(&bc_->demos[k]);
    L = std::max(L, bc_->demos[k].states.size(0));
  }
  // Every step of each demo (a shorter demo repeats its last step; the loss is a fixed function of the weights).
  torch::Tensor rows = torch::empty({static_cast<int64_t>(group.size()), L}, torch::kLong);
  for (size_t k = 0; k < group.size(); ++k)
    rows[static_cast<int64_t>(k)] = torch::arange(L).clamp_max(group[k]->states.size(0) - 1);
  bc_->actor->eval();
  const double loss = bc_loss(*bc_, c, group, rows).item<double>();
  bc_->actor->train();
  return loss;
}

OSIL_REGISTER_LEARNER(Trans4osilLearner, "trans4osil",
                      "Trans4OSIL: the transformer actor trained offline by behaviour cloning on the demos");

}  // namespace osil::baselines
