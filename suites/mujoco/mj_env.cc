// SPDX-License-Identifier: MIT
#include "suites/mujoco/mj_env.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "suites/core/error.h"

namespace osil::mujoco {

size_t full_state_size(const mjModel& m) {
  return 1 + static_cast<size_t>(m.nq + m.nv + m.na + 3 * m.nmocap + 4 * m.nmocap + m.nv);
}

void get_full_state(const mjModel& m, const mjData& d, double* out) {
  *out++ = d.time;
  out = std::copy(d.qpos, d.qpos + m.nq, out);
  out = std::copy(d.qvel, d.qvel + m.nv, out);
  out = std::copy(d.act, d.act + m.na, out);
  out = std::copy(d.mocap_pos, d.mocap_pos + 3 * m.nmocap, out);
  out = std::copy(d.mocap_quat, d.mocap_quat + 4 * m.nmocap, out);
  std::copy(d.qacc_warmstart, d.qacc_warmstart + m.nv, out);
}

void set_full_state(const mjModel& m, const double* in, mjData& d) {
  d.time = *in++;
  std::copy(in, in + m.nq, d.qpos), in += m.nq;
  std::copy(in, in + m.nv, d.qvel), in += m.nv;
  std::copy(in, in + m.na, d.act), in += m.na;
  std::copy(in, in + 3 * m.nmocap, d.mocap_pos), in += 3 * m.nmocap;
  std::copy(in, in + 4 * m.nmocap, d.mocap_quat), in += 4 * m.nmocap;
  std::copy(in, in + m.nv, d.qacc_warmstart);
}

namespace {

// mj_kinematics renormalises the quaternions it reads and writes them back to qpos; run on a restored state that
// was already normalised it moves them by an ulp and the trajectory drifts. Keep qpos as it was restored.
void kinematics_keeping_qpos(const mjModel& m, mjData& d, std::vector<double>& scratch) {
  scratch.assign(d.qpos, d.qpos + m.nq);
  mj_kinematics(&m, &d);
  std::copy(scratch.begin(), scratch.end(), d.qpos);
}

// mj_step checks qpos, qvel and qacc for NaN, Inf or values past mjMAXVAL; on one it warns, resets mjData to the
// model's defaults (keeping the warning's count) and steps on, so an episode would continue from a state no demo
// has. The counts are cleared before each mj_step so a blow-up reads as a count above zero.
constexpr int kInstabilityWarnings[] = {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC};

void clear_instability_warnings(mjData& d) {
  for (int w : kInstabilityWarnings) d.warning[w].number = 0;
}

bool blew_up(const mjData& d) {
  return std::any_of(std::begin(kInstabilityWarnings), std::end(kInstabilityWarnings),
                     [&](int w) { return d.warning[w].number > 0; });
}

}  // namespace

MjEnv::MjEnv(std::shared_ptr<const MjTask> task, bool disturb)
    : task_(std::move(task)),
      model_(bundled_model(task_->def().model)),
      data_(make_data(*model_)),
      setting_disturb_(disturb),
      full_dim_(full_state_size(*model_)),
      full_stride_(full_dim_),
      obs_(task_->def().obs_space.dim()),
      action_(task_->def().act_space.dim()) {
  result_.obs = obs_.data();
}

void MjEnv::begin(uint64_t seed, bool disturb) {
  ep_ = EpisodeState();
  ep_.disturb = disturb;
  ep_.rng.reseed(derive_seed(seed, "mujoco/disturbance"));
  if (disturb) task_->disturb_at_reset(*model_, *data_, ep_);
  // Positions for the first observation; mj_kinematics is all observe() and success() read.
  kinematics_keeping_qpos(*model_, *data_, scratch_);
  task_->begin_episode(*model_, *data_, ep_);
  task_->observe(*model_, *data_, ep_, obs_.data());
}

const float* MjEnv::reset_variant(const std::vector<double>& params, uint64_t seed, bool disturb) {
  mj_resetData(model_.get(), data_.get());
  Rng rng(derive_seed(seed, "mujoco/start"));
  task_->reset_to_variant(params, rng, *model_, *data_);
  begin(seed, setting_disturb_ && disturb);
  return obs_.data();
}

const float* MjEnv::reset(const EpisodeSpec& spec) {
  if (!spec.demo) throw InputError("MjEnv::reset needs a demo (the task variant)");
  const Demo& demo = *spec.demo;
  const bool disturb = setting_disturb_ && spec.disturb;
  if (demo.full_states.empty()) return reset_variant(demo.variant.params, spec.seed, disturb);
  if (demo.full_states.size() != static_cast<size_t>(demo.length) * full_stride_)
    throw InputError("demo " + std::to_string(demo.id) + " has " + std::to_string(demo.full_states.size()) +
                     " full-state values; this model needs " + std::to_string(full_stride_) + " per step");
  const int k = std::clamp(spec.start_step, 0, demo.length - 1);
  mj_resetData(model_.get(), data_.get());
  set_full_state(*model_, demo.full_states.data() + static_cast<size_t>(k) * full_stride_, *data_);
  const double noise = spec.start_noise < 0 ? task_->def().start_noise : spec.start_noise;
  if (noise > 0) {
    Rng rng(derive_seed(spec.seed, "mujoco/start-noise"));
    task_->perturb_start(noise, rng, *model_, *data_);
  }
  begin(spec.seed, disturb);
  return obs_.data();
}

const StepResult& MjEnv::step(const float* action) {
  const Box& space = task_->def().act_space;
  for (size_t i = 0; i < action_.size(); ++i) {
    const float a = std::isfinite(action[i]) ? action[i] : 0.0f;  // a NaN must not poison the simulator
    action_[i] = std::clamp(a, space.low[i], space.high[i]);
  }
  if (ep_.disturb) task_->disturb(action_.data(), *model_, *data_, ep_);
  task_->apply_action(action_.data(), *model_, *data_);
  bool failed = false, unstable = false;
  for (int i = 0; i < task_->def().frame_skip && !failed; ++i) {
    clear_instability_warnings(*data_);
    mj_step(model_.get(), data_.get());
    unstable = blew_up(*data_);  // the state is MuJoCo's reset now: the episode ends here, as a failure
    failed = unstable || task_->failure(*model_, *data_);
  }
  mj_kinematics(model_.get(), data_.get());
  ++ep_.t;
  task_->observe(*model_, *data_, ep_, obs_.data());
  task_->end_step(*model_, *data_, ep_);
  result_.obs = obs_.data();
  result_.info.success = !failed && task_->success(*model_, *data_);
  result_.info.failure = failed;
  result_.info.unstable = unstable;
  result_.info.disturbances = ep_.disturbances;
  result_.terminated = failed || (task_->def().terminate_on_success && result_.info.success);
  result_.truncated = !result_.terminated && ep_.t >= task_->def().horizon;
  // The task reward R_omega is sparse, as in VPAM: 1 when the episode ends in success, -1 when it fails. Learners
  // shape their own.
  result_.reward = failed ? -1.0 : (result_.terminated || result_.truncated) && result_.info.success ? 1.0 : 0.0;
  return result_;
}

void MjEnv::set_full_state_stride(size_t stride) {
  if (stride < full_dim_)
    throw InputError("full-state stride " + std::to_string(stride) + " is below this model's " +
                     std::to_string(full_dim_) + " values per step");
  full_stride_ = stride;
}

MjEnv::Snapshot MjEnv::save() const {
  Snapshot s;
  s.sim.resize(full_dim_);
  get_full_state(*model_, *data_, s.sim.data());
  s.episode = ep_;
  s.obs = obs_;
  return s;
}

void MjEnv::restore(const Snapshot& s) {
  if (s.sim.size() != full_dim_) throw InputError("MjEnv::restore: snapshot of another model");
  set_full_state(*model_, s.sim.data(), *data_);
  kinematics_keeping_qpos(*model_, *data_, scratch_);
  ep_ = s.episode;
  obs_ = s.obs;
}

}  // namespace osil::mujoco
