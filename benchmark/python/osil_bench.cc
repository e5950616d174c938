// SPDX-License-Identifier: MIT
// `import osil_bench`: the suites, their datasets and envs with Gymnasium's API, a vectorised env stepped without the
// GIL, and the harness: evaluate() scores a Python learner on the protocol's fixed episodes and writes the same run
// files and leaderboard as the C++ learners (docs/python.md).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <map>
#include <memory>
#include <mutex>
#include <regex>
#include <string>
#include <vector>

#include "benchmark/learner.h"
#include "benchmark/runner.h"
#include "suites/core/demo.h"
#include "suites/core/env.h"
#include "suites/core/error.h"
#include "suites/core/suite.h"
#include "suites/mujoco/mj_model.h"

namespace py = pybind11;

namespace osil::python {
namespace {

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

json to_json(const py::handle& obj) {
  const std::string text = py::module_::import("json").attr("dumps")(obj).cast<std::string>();
  return json::parse(text);
}
py::object from_json(const json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

FloatArray rows(const std::vector<float>& v, size_t width) {
  const size_t n = width == 0 ? 0 : v.size() / width;
  FloatArray a({n, width});
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::dict box_dict(const Box& b) {
  py::dict d;
  d["low"] = FloatArray(static_cast<py::ssize_t>(b.low.size()), b.low.data());
  d["high"] = FloatArray(static_cast<py::ssize_t>(b.high.size()), b.high.data());
  d["shape"] = py::make_tuple(b.dim());
  d["names"] = b.names;
  return d;
}

// A Box as Python sees it: low, high, shape, names, dtype (Gymnasium's Box attributes).
struct PyBox {
  Box box;
  FloatArray low() const { return FloatArray(static_cast<py::ssize_t>(box.low.size()), box.low.data()); }
  FloatArray high() const { return FloatArray(static_cast<py::ssize_t>(box.high.size()), box.high.data()); }
  py::tuple shape() const { return py::make_tuple(box.dim()); }
  bool contains(const FloatArray& x) const {
    if (static_cast<size_t>(x.size()) != box.dim()) return false;
    for (size_t i = 0; i < box.dim(); ++i)
      if (!(x.data()[i] >= box.low[i] && x.data()[i] <= box.high[i])) return false;
    return true;
  }
};

// A dataset kept alive by every demo, env and vector env made from it.
struct PyDataset {
  std::shared_ptr<const Suite> suite;
  std::string setting;
  std::shared_ptr<const Dataset> data;
};

struct PyDemo {
  std::shared_ptr<const Dataset> owner;
  const Demo* demo = nullptr;
};

PyDemo demo_of(const PyDataset& d, int id) {
  if (id < 0 || id >= static_cast<int>(d.data->demos.size()))
    throw InputError("demo " + std::to_string(id) + " is not in the dataset (0.." +
                     std::to_string(d.data->demos.size() - 1) + ")");
  return {d.data, &d.data->demos[static_cast<size_t>(id)]};
}

EpisodeSpec spec_from(const PyDataset& d, const py::object& demo, uint64_t seed, bool disturb, int start_step) {
  EpisodeSpec s;
  if (demo.is_none()) {
    const auto seen = d.data->split("seen");
    if (seen.empty()) throw InputError("the dataset has no seen demo; pass options={'demo': ...}");
    s.demo = seen[0];
  } else if (py::isinstance<py::int_>(demo)) {
    s.demo = demo_of(d, demo.cast<int>()).demo;
  } else {
    const PyDemo& pd = demo.cast<const PyDemo&>();
    if (pd.owner != d.data) throw InputError("the demo belongs to another dataset than this env's");
    s.demo = pd.demo;
  }
  if (start_step < 0 || start_step >= s.demo->length)
    throw InputError("start_step " + std::to_string(start_step) + " is outside the demo (0.." +
                     std::to_string(s.demo->length - 1) + ")");
  s.seed = seed;
  s.disturb = disturb;
  s.start_step = start_step;
  return s;
}

py::dict info_dict(const StepInfo& i) {
  py::dict d;
  d["success"] = i.success;
  d["failure"] = i.failure;
  d["unstable"] = i.unstable;
  d["disturbances"] = i.disturbances;
  return d;
}

// One env with Gymnasium's API: reset(seed=, options=) -> (obs, info); step(a) -> (obs, reward, terminated,
// truncated, info). options: demo (a Demo or its id; default the first seen demo), disturb (default True),
// start_step (default 0).
class PyEnv {
 public:
  explicit PyEnv(const PyDataset& d) : data_(d), env_(d.suite->make_env(d.setting, *d.data)) {
    obs_space_.box = env_->observation_space();
    act_space_.box = env_->action_space();
  }
  py::tuple reset(const py::object& seed, const py::object& options) {
    if (!seed.is_none()) seed_ = seed.cast<uint64_t>();
    py::dict o = options.is_none() ? py::dict() : options.cast<py::dict>();
    const EpisodeSpec s = spec_from(data_, o.contains("demo") ? py::object(o["demo"]) : py::none(), seed_,
                                    o.contains("disturb") ? o["disturb"].cast<bool>() : true,
                                    o.contains("start_step") ? o["start_step"].cast<int>() : 0);
    ++seed_;  // a reset without a seed starts another episode
    const float* obs = env_->reset(s);
    started_ = true;
    py::dict info;
    info["disturbances"] = env_->disturbances();
    return py::make_tuple(FloatArray(static_cast<py::ssize_t>(obs_space_.box.dim()), obs), info);
  }
  py::tuple step(const FloatArray& action) {
    if (!started_) throw InputError("step() before reset()");
    if (static_cast<size_t>(action.size()) != act_space_.box.dim())
      throw InputError("the action has " + std::to_string(action.size()) + " numbers, the env takes " +
                       std::to_string(act_space_.box.dim()));
    const StepResult& r = env_->step(action.data());
    return py::make_tuple(FloatArray(static_cast<py::ssize_t>(obs_space_.box.dim()), r.obs), r.reward, r.terminated,
                          r.truncated, info_dict(r.info));
  }
  const PyBox& observation_space() const { return obs_space_; }
  const PyBox& action_space() const { return act_space_; }
  int horizon() const { return env_->horizon(); }
  Env& env() { return *env_; }

 private:
  PyDataset data_;
  std::unique_ptr<Env> env_;
  PyBox obs_space_, act_space_;
  uint64_t seed_ = 0;
  bool started_ = false;
};

// N envs stepped in one call with the GIL released. reset(seeds, demos) starts env i on seeds[i] and demo
// demos[i % len(demos)]. Without autoreset, an env whose episode ended keeps its last observation until
// reset_one(i, ...) (or reset()) starts it again. With autoreset, step() restarts it at once, in C++ ("same-step",
// as Stable-Baselines3's VecEnv): its row of the returned observations is the next episode's first, the ended
// episode's last is in final_obs. Env i's k-th episode (k = 0 at reset) has seed seeds[i] + k * n and demo
// demos[(i + k * n) % len(demos)]: a fixed schedule, so a run is reproducible; demo_indices names each env's demo.
class PyVectorEnv {
 public:
  PyVectorEnv(const PyDataset& d, int n, bool autoreset) : data_(d), autoreset_(autoreset) {
    if (n < 1) throw InputError("num_envs must be at least 1");
    for (int i = 0; i < n; ++i) envs_.push_back(d.suite->make_env(d.setting, *d.data));
    od_ = envs_[0]->observation_space().dim();
    ad_ = envs_[0]->action_space().dim();
    obs_.assign(static_cast<size_t>(n) * od_, 0.0f);
    final_obs_.assign(obs_.size(), 0.0f);
    first_seed_.assign(static_cast<size_t>(n), 0);
    episode_.assign(static_cast<size_t>(n), 0);
    demo_index_.assign(static_cast<size_t>(n), -1);
  }
  int num_envs() const { return static_cast<int>(envs_.size()); }
  bool autoreset() const { return autoreset_; }
  FloatArray reset(const std::vector<uint64_t>& seeds, const py::object& demos, bool disturb) {
    if (seeds.size() != envs_.size()) throw InputError("reset needs one seed per env");
    std::vector<EpisodeSpec> pool;
    if (demos.is_none()) {
      pool.push_back(spec_from(data_, py::none(), 0, disturb, 0));
    } else {
      for (const py::handle demo : demos.cast<py::list>())
        pool.push_back(spec_from(data_, py::reinterpret_borrow<py::object>(demo), 0, disturb, 0));
      if (pool.empty()) throw InputError("reset needs at least one demo (or None: the first seen demo)");
    }
    pool_ = std::move(pool);
    first_seed_ = seeds;
    {
      py::gil_scoped_release release;
      for (size_t i = 0; i < envs_.size(); ++i) {
        episode_[i] = 0;
        start(i);
      }
    }
    return rows(obs_, od_);
  }
  FloatArray reset_one(int i, uint64_t seed, const py::object& demo, bool disturb) {
    if (i < 0 || i >= num_envs()) throw InputError("env index " + std::to_string(i) + " out of range");
    const EpisodeSpec s = spec_from(data_, demo, seed, disturb, 0);
    const auto k = static_cast<size_t>(i);
    demo_index_[k] = -1;
    for (size_t p = 0; p < pool_.size(); ++p)
      if (pool_[p].demo == s.demo) demo_index_[k] = static_cast<int>(p);
    const float* o = envs_[k]->reset(s);
    std::copy(o, o + od_, obs_.data() + k * od_);
    return FloatArray(static_cast<py::ssize_t>(od_), o);
  }
  // (obs [n, obs_dim], reward [n], terminated [n], truncated [n], success [n], failure [n])
  py::tuple step(const FloatArray& actions) {
    const size_t n = envs_.size();
    if (static_cast<size_t>(actions.size()) != n * ad_)
      throw InputError("step needs actions of shape (" + std::to_string(n) + ", " + std::to_string(ad_) + ")");
    if (pool_.empty()) throw InputError("step() before reset()");
    py::array_t<double> reward(static_cast<py::ssize_t>(n));
    py::array_t<bool> terminated(static_cast<py::ssize_t>(n)), truncated(static_cast<py::ssize_t>(n)),
        success(static_cast<py::ssize_t>(n)), failure(static_cast<py::ssize_t>(n));
    double* rw = reward.mutable_data();
    bool *te = terminated.mutable_data(), *tr = truncated.mutable_data(), *su = success.mutable_data(),
         *fa = failure.mutable_data();
    const float* a = actions.data();
    {
      py::gil_scoped_release release;
      for (size_t i = 0; i < n; ++i) {
        const StepResult& r = envs_[i]->step(a + i * ad_);
        std::copy(r.obs, r.obs + od_, obs_.data() + i * od_);
        rw[i] = r.reward, te[i] = r.terminated, tr[i] = r.truncated, su[i] = r.info.success, fa[i] = r.info.failure;
        if (autoreset_ && (r.terminated || r.truncated)) {
          std::copy(r.obs, r.obs + od_, final_obs_.data() + i * od_);
          ++episode_[i];
          start(i);
        }
      }
    }
    return py::make_tuple(rows(obs_, od_), reward, terminated, truncated, success, failure);
  }
  FloatArray final_obs() const { return rows(final_obs_, od_); }
  py::array_t<int> demo_indices() const {
    py::array_t<int> out(static_cast<py::ssize_t>(demo_index_.size()));
    std::copy(demo_index_.begin(), demo_index_.end(), out.mutable_data());
    return out;
  }

 private:
  // Starts env i's episode episode_[i] on the schedule above (GIL not needed: no Python object is touched).
  void start(size_t i) {
    const uint64_t n = envs_.size(), k = episode_[i];
    const size_t p = static_cast<size_t>((i + k * n) % pool_.size());
    EpisodeSpec s = pool_[p];
    s.seed = first_seed_[i] + k * n;
    demo_index_[i] = static_cast<int>(p);
    const float* o = envs_[i]->reset(s);
    std::copy(o, o + od_, obs_.data() + i * od_);
  }

  PyDataset data_;
  bool autoreset_ = false;
  std::vector<std::unique_ptr<Env>> envs_;
  size_t od_ = 0, ad_ = 0;
  std::vector<float> obs_, final_obs_;
  std::vector<EpisodeSpec> pool_;
  std::vector<uint64_t> first_seed_, episode_;
  std::vector<int> demo_index_;
};

// A Python learner behind the C++ Learner interface: `imitator(demo)` returns a callable obs -> action; `train(ctx)`
// and `config()` are optional.
class PyImitator : public Imitator {
 public:
  PyImitator(py::object act, size_t od, size_t ad) : act_(std::move(act)), od_(od), ad_(ad) {}
  ~PyImitator() override {
    py::gil_scoped_acquire gil;
    act_ = py::object();
  }
  void reset() override {
    py::gil_scoped_acquire gil;
    if (py::hasattr(act_, "reset")) act_.attr("reset")();
  }
  void act(const float* obs, float* action) override {
    py::gil_scoped_acquire gil;
    const FloatArray a = FloatArray::ensure(act_(FloatArray(static_cast<py::ssize_t>(od_), obs)));
    if (!a || static_cast<size_t>(a.size()) != ad_)
      throw InputError("the Python imitator returned " + std::to_string(a ? a.size() : 0) + " numbers, the env takes " +
                       std::to_string(ad_));
    std::copy(a.data(), a.data() + ad_, action);
  }

 private:
  py::object act_;
  size_t od_, ad_;
};

class PyLearner : public Learner {
 public:
  explicit PyLearner(py::object policy) : policy_(std::move(policy)) {}
  ~PyLearner() override {
    py::gil_scoped_acquire gil;
    policy_ = py::object();
  }
  json config() const override {
    py::gil_scoped_acquire gil;
    if (py::hasattr(policy_, "config")) return to_json(policy_.attr("config")());
    return {{"python_class", py::str(policy_.get_type().attr("__qualname__")).cast<std::string>()}};
  }
  void train(const TrainContext& ctx) override {
    py::gil_scoped_acquire gil;
    if (!py::hasattr(policy_, "train")) return;
    py::dict c;
    std::vector<py::object> seen, val;
    for (const Demo* d : ctx.seen) seen.push_back(py::cast(PyDemo{nullptr, d}));
    for (const Demo* d : ctx.val_demo) val.push_back(py::cast(PyDemo{nullptr, d}));
    c["seen"] = seen;
    c["val_demo"] = val;
    c["seed"] = ctx.seed;
    c["budget"] = ctx.budget.name;
    c["observation_space"] = box_dict(spaces_.observation);
    c["action_space"] = box_dict(spaces_.action);
    c["horizon"] = spaces_.horizon;
    policy_.attr("train")(c);
  }
  std::unique_ptr<Imitator> imitator(const Demo& demo) const override {
    py::gil_scoped_acquire gil;
    py::object act = policy_.attr("imitator")(PyDemo{nullptr, &demo});
    return std::make_unique<PyImitator>(std::move(act), spaces_.observation.dim(), spaces_.action.dim());
  }

 private:
  py::object policy_;
};

// Python learners by name: registered once each, then bound to the object of the latest evaluate() call.
std::map<std::string, py::object>& python_learners() {
  static auto* m = new std::map<std::string, py::object>();  // never destroyed: outlives the interpreter's objects
  return *m;
}

py::object evaluate_python(const py::object& policy, const std::string& suite, const std::vector<std::string>& settings,
                           const std::string& name, int seeds, int first_seed, const std::string& budget,
                           const std::string& out, const std::string& splits, const std::string& variant, bool force) {
  if (!std::regex_match(name, std::regex("[a-z][a-z0-9_-]{0,63}")))
    throw InputError("learner name '" + name + "' must be 1..64 lowercase letters, digits, '-' or '_'");
  auto& learners = python_learners();
  if (!learners.count(name)) {
    LearnerRegistry::instance().add(name, "a Python learner (osil_bench.evaluate)", [name] {
      py::gil_scoped_acquire gil;
      return std::unique_ptr<Learner>(new PyLearner(python_learners().at(name)));
    });
  }
  learners[name] = policy;
  RunRequest req;
  req.suite = suite;
  req.settings = settings;
  req.learner = name;
  req.seeds = seeds;
  req.first_seed = first_seed;
  req.budget = budget;
  req.out_dir = out;
  req.splits = splits;
  req.variant = variant;
  req.force = force;
  const int failed = run(req);
  if (failed > 0)
    throw InputError(std::to_string(failed) + " cell(s) failed; their run files in '" + out + "' say why");
  return from_json(read_json_file(out + "/leaderboard.json"));
}

}  // namespace
}  // namespace osil::python

PYBIND11_MODULE(osil_bench, m) {
  using namespace osil;
  using namespace osil::python;
  m.doc() = "osil-bench: runtime one-shot imitation learning under unforeseen changes (docs/python.md)";
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);

  m.def(
      "suites", [] { return SuiteRegistry::instance().names(); }, "The suites' names.");
  m.def(
      "settings",
      [](const std::string& suite) {
        std::vector<std::string> names;
        for (const SettingInfo& s : SuiteRegistry::instance().create(suite)->settings()) names.push_back(s.name);
        return names;
      },
      py::arg("suite"), "A suite's settings.");
  m.def(
      "learners",
      [] {
        std::vector<std::string> names;
        for (const auto& e : LearnerRegistry::instance().entries()) names.push_back(e.name);
        return names;
      },
      "The registered learners' names (C++ and Python).");

  m.def(
      "mujoco_assets", [] { return mujoco::assets_dir(); },
      "The folder the MuJoCo suites load their models from: an installed copy, else the source tree's.");

  py::class_<PyBox>(m, "Box", "Bounds of an observation or action (Gymnasium's Box attributes).")
      .def_property_readonly("low", &PyBox::low)
      .def_property_readonly("high", &PyBox::high)
      .def_property_readonly("shape", &PyBox::shape)
      .def_property_readonly("names", [](const PyBox& b) { return b.box.names; })
      .def_property_readonly("dtype", [](const PyBox&) { return py::dtype::of<float>(); })
      .def("contains", &PyBox::contains)
      .def("__repr__", [](const PyBox& b) { return "Box(shape=(" + std::to_string(b.box.dim()) + ",), float32)"; });

  py::class_<PyDemo>(m, "Demo", "One demonstration: states [T, obs_dim] and actions [T, act_dim] as numpy arrays.")
      .def_property_readonly("id", [](const PyDemo& d) { return d.demo->id; })
      .def_property_readonly("length", [](const PyDemo& d) { return d.demo->length; })
      .def_property_readonly("world", [](const PyDemo& d) { return d.demo->variant.world; })
      .def_property_readonly("states",
                             [](const PyDemo& d) {
                               return rows(d.demo->states, d.demo->states.size() / static_cast<size_t>(d.demo->length));
                             })
      .def_property_readonly("actions",
                             [](const PyDemo& d) {
                               return rows(d.demo->actions,
                                           d.demo->actions.size() / static_cast<size_t>(d.demo->length));
                             })
      .def("__len__", [](const PyDemo& d) { return d.demo->length; });

  py::class_<PyDataset>(m, "Dataset", "A setting's demonstrations and their splits.")
      .def_static(
          "generate",
          [](const std::string& suite, const std::string& setting, uint64_t seed, const std::string& scale) {
            std::shared_ptr<const Suite> s = SuiteRegistry::instance().create(suite);
            auto data = std::make_shared<const Dataset>(s->generate_dataset(setting, seed, scale));
            return PyDataset{s, setting, data};
          },
          py::arg("suite"), py::arg("setting"), py::arg("seed") = 0, py::arg("scale") = "full",
          "The setting's dataset, as every run generates it (scale 'full' or 'smoke').")
      .def_property_readonly("suite", [](const PyDataset& d) { return d.suite->name(); })
      .def_property_readonly("setting", [](const PyDataset& d) { return d.setting; })
      .def_property_readonly("checksum",
                             [](const PyDataset& d) { return dataset_to_json(*d.data)["checksum"].get<std::string>(); })
      .def("split_names",
           [](const PyDataset& d) {
             std::vector<std::string> names;
             for (const auto& [name, ids] : d.data->splits) names.push_back(name);
             return names;
           })
      .def(
          "split",
          [](const PyDataset& d, const std::string& name) {
            std::vector<PyDemo> out;
            for (const Demo* demo : d.data->split(name)) out.push_back({d.data, demo});
            return out;
          },
          py::arg("name"),
          "A split's demos (seen, val_demo, val_map: what a learner may see; new_demo, new_map: test).")
      .def("demo", &demo_of, py::arg("id"))
      .def("make_env", [](const PyDataset& d) { return std::make_unique<PyEnv>(d); })
      .def(
          "make_vector_env",
          [](const PyDataset& d, int n, bool autoreset) { return std::make_unique<PyVectorEnv>(d, n, autoreset); },
          py::arg("num_envs"), py::kw_only(), py::arg("autoreset") = false);

  py::class_<PyEnv>(m, "Env", "An env with Gymnasium's API and semantics.")
      .def("reset", &PyEnv::reset, py::kw_only(), py::arg("seed") = py::none(), py::arg("options") = py::none())
      .def("step", &PyEnv::step, py::arg("action"))
      .def_property_readonly("observation_space", &PyEnv::observation_space)
      .def_property_readonly("action_space", &PyEnv::action_space)
      .def_property_readonly("horizon", &PyEnv::horizon);

  py::class_<PyVectorEnv>(m, "VectorEnv",
                          "N envs stepped in one call, without the GIL; with autoreset, ended envs restart in C++.")
      .def_property_readonly("num_envs", &PyVectorEnv::num_envs)
      .def_property_readonly("autoreset", &PyVectorEnv::autoreset)
      .def_property_readonly("final_obs", &PyVectorEnv::final_obs,
                             "With autoreset: the last observation of each env's episode that ended at the last step.")
      .def_property_readonly("demo_indices", &PyVectorEnv::demo_indices,
                             "Which of reset()'s demos each env's current episode follows (-1: another).")
      .def("reset", &PyVectorEnv::reset, py::arg("seeds"), py::arg("demos") = py::none(), py::arg("disturb") = true)
      .def("reset_one", &PyVectorEnv::reset_one, py::arg("index"), py::arg("seed"), py::arg("demo") = py::none(),
           py::arg("disturb") = true)
      .def("step", &PyVectorEnv::step, py::arg("actions"));

  m.def("evaluate", &evaluate_python, py::arg("learner"), py::arg("suite"), py::arg("settings"), py::kw_only(),
        py::arg("name"), py::arg("seeds") = 3, py::arg("first_seed") = 0, py::arg("budget") = "quick",
        py::arg("out") = "out", py::arg("splits") = "all", py::arg("variant") = "", py::arg("force") = false,
        "Trains (learner.train(ctx), if it has one) and scores a Python learner on the protocol's episodes: run files "
        "under out/<suite>/<setting>/<name>/seed_<k>.json and out/leaderboard.json, as `osil-bench run` writes them. "
        "learner.imitator(demo) returns a callable obs -> action (and may have reset()). Returns the leaderboard.");
}
