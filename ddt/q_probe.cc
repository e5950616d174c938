// SPDX-License-Identifier: MIT
#include "ddt/q_probe.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "ddt/ddt_learner.h"
#include "suites/core/error.h"

namespace osil::ddt {

std::vector<float> planar_probe_moves() {
  std::vector<float> moves;
  moves.reserve(64);
  for (const double length : {0.5, 1.0})  // [world units]
    for (int k = 0; k < 16; ++k) {
      moves.push_back(static_cast<float>(length * std::cos(k * M_PI / 8)));
      moves.push_back(static_cast<float>(length * std::sin(k * M_PI / 8)));
    }
  return moves;
}

namespace {

class QProbe : public StepProbe {
 public:
  QProbe(const DdtLearner& learner, const Demo& demo, const Box& observation)
      : learner_(learner), demo_(demo), observation_(observation), moves_(planar_probe_moves()) {}

  std::string header() const override {
    std::string h = "step,x,y";
    for (const std::string& n : observation_.names) h += ",obs:" + n;
    return h +
           ",nearest_demo_step,policy_dx,policy_dy,q_policy,q_stay,demo_dx,demo_dy,q_demo,best_dx,best_dy,q_best,"
           "nearest_demo_dist [world units]";
  }

  std::string row(int step, const float* obs, const float* action, const double* sim) override {
    // The nearest demo step by position (the reward's i*), its action, and the probe moves.
    const int nearest = demo_.nearest_sim_step(sim, 2);
    const float* demo_action = demo_.action(nearest, 2);
    std::vector<float> moves = moves_;
    moves.insert(moves.end(), {action[0], action[1], 0.0f, 0.0f, demo_action[0], demo_action[1]});
    std::vector<float> q;
    if (!learner_.q_values(demo_, obs, moves, &q))
      throw InputError("--q-probe: no critic loaded (give a training checkpoint, seed_<k>.ckpt, as --model)");
    const size_t n_grid = moves_.size() / 2;
    const size_t best = static_cast<size_t>(std::max_element(q.begin(), q.begin() + n_grid) - q.begin());
    std::ostringstream r;
    r << step << "," << sim[0] << "," << sim[1];
    for (size_t i = 0; i < observation_.dim(); ++i) r << "," << obs[i];
    r << "," << nearest << "," << action[0] << "," << action[1] << "," << q[n_grid] << "," << q[n_grid + 1] << ","
      << demo_action[0] << "," << demo_action[1] << "," << q[n_grid + 2] << "," << moves[2 * best] << ","
      << moves[2 * best + 1] << "," << q[best] << ","
      << std::hypot(sim[0] - demo_.sim_states[2 * static_cast<size_t>(nearest)],
                    sim[1] - demo_.sim_states[2 * static_cast<size_t>(nearest) + 1]);
    return r.str();
  }

 private:
  const DdtLearner& learner_;
  const Demo& demo_;
  Box observation_;
  std::vector<float> moves_;
};

}  // namespace

std::unique_ptr<StepProbe> make_q_probe(const DdtLearner& learner, const Demo& demo, const Box& observation) {
  if (learner.ddt_config().critic.act_dim != 2 || demo.sim_states.size() != 2 * static_cast<size_t>(demo.length))
    throw InputError("--q-probe rates planar moves: it needs a 2-d action and a 2-d simulator state (vpam)");
  return std::make_unique<QProbe>(learner, demo, observation);
}

}  // namespace osil::ddt
