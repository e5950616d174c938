// SPDX-License-Identifier: MIT
// The command line, run as a user would: exit codes, one-line messages, no partial files.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <vector>

#include "metrics/schema.h"
#include "suites/core/demo.h"
#include "suites/core/io.h"

namespace {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string output;  // stdout and stderr
};

Result cli(const std::string& args) {
  const std::string cmd = std::string(OSIL_CLI_PATH) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 512> buf;
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = ::pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string tmp(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("osil-cli-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return (d / name).string();
}

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

TEST(Cli, ListShowsSuitesSettingsAndLearners) {
  const Result r = cli("list");
  EXPECT_EQ(r.code, 0);
  for (const char* s : {"vpam", "multi-map/obstacles/no-coords", "match", "replay"})
    EXPECT_NE(r.output.find(s), std::string::npos) << s;
}

TEST(Cli, UnknownNamesGiveOneLineAndExitTwo) {
  for (const char* args : {"run --suite nosuch --learner match", "run --learner nosuch --budget smoke",
                           "run --learner match --setting single-map/foo/coords", "run --learner match --seeds 0",
                           "run --learner match --budget enormous", "demos --setting x --out /tmp/x.json",
                           "render --setting single-map/obstacles/coords --demo 100000 --budget smoke --out /tmp/x.svg",
                           "leaderboard /nonexistent", "curves /nonexistent", "frobnicate",
                           "run --learner match --budget smoke --learner-option lr=1",
                           "run --learner ddt --budget smoke --learner-option nosuch=1",
                           "run --learner ddt --budget smoke --learner-option lr=abc",
                           "run --learner ddt --budget smoke --learner-option lr", "run --learner match --jobs 0",
                           "run --learner match --shard 3/2"}) {
    const Result r = cli(args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.output;
    EXPECT_EQ(lines(r.output), 1) << args << ": " << r.output;
  }
  const Result r = cli("run --learner nosuch");
  EXPECT_NE(r.output.find("expected one of: cbmrl, dcrl, ddt, match, replay, trans4osil"), std::string::npos)
      << r.output;
}

TEST(Cli, DemosAreDeterministicBytes) {
  const std::string a = tmp("a.json"), b = tmp("b.json"), c = tmp("c.cbor");
  ASSERT_EQ(cli("demos --setting single-map/obstacles/coords --seed 3 --out " + a).code, 0);
  ASSERT_EQ(cli("demos --setting single-map/obstacles/coords --seed 3 --out " + b).code, 0);
  ASSERT_EQ(cli("demos --setting single-map/obstacles/coords --seed 3 --out " + c).code, 0);
  std::ifstream fa(a), fb(b);
  const std::string sa((std::istreambuf_iterator<char>(fa)), {}), sb((std::istreambuf_iterator<char>(fb)), {});
  EXPECT_EQ(sa, sb);
  EXPECT_EQ(osil::dataset_to_json(osil::load_dataset(c)).dump(), osil::dataset_to_json(osil::load_dataset(a)).dump());
}

TEST(Cli, BadDatasetsAreRefusedAndNothingIsWritten) {
  const std::string good = tmp("good.json"), cut = tmp("cut.json"), out = tmp("never");
  ASSERT_EQ(cli("demos --setting single-map/obstacles/coords --budget smoke --out " + good).code, 0);
  {
    std::ifstream in(good);
    const std::string s((std::istreambuf_iterator<char>(in)), {});
    std::ofstream o(cut);
    o << s.substr(0, s.size() - 100);
  }
  fs::remove_all(out);
  Result r = cli("run --learner match --setting single-map/obstacles/coords --dataset " + cut + " --out " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(cut), std::string::npos);
  EXPECT_FALSE(fs::exists(out));
  // Right file, wrong setting (8-ray observations expected, 10 given).
  r = cli("run --learner match --setting single-map/obstacles/no-coords --dataset " + good + " --out " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("obs_dim"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  // The same dataset with its own setting works.
  r = cli("run --learner match --setting single-map/obstacles/coords --budget smoke --seeds 1 --quiet --dataset " +
          good + " --out " + out);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out + "/leaderboard.json"));
}

TEST(Cli, LeaderboardFormats) {
  const std::string out = tmp("lb");
  fs::remove_all(out);
  ASSERT_EQ(
      cli("run --learner replay --setting multi-map/obstacles/coords --budget smoke --seeds 2 --quiet --out " + out)
          .code,
      0);
  Result r = cli("leaderboard " + out + " --format md --reps 1000");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("| vpam"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("new_map"), std::string::npos);
  r = cli("leaderboard " + out + " --format json");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("\"schema_version\""), std::string::npos);
  r = cli("leaderboard " + out + " --format xml");
  EXPECT_EQ(r.code, 2);
}

TEST(Cli, CompareTwoLearnersOnTheSameEpisodes) {
  const std::string replay = tmp("cmp-replay"), match = tmp("cmp-match");
  for (const auto& [learner, out] : {std::pair{"replay", replay}, {"match", match}}) {
    fs::remove_all(out);
    ASSERT_EQ(cli(std::string("run --learner ") + learner +
                  " --setting multi-map/obstacles/coords --budget smoke --seeds 2 --quiet --out " + out)
                  .code,
              0);
  }
  Result r = cli("compare " + replay + " " + match + " --reps 200");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("Candidate (match) minus baseline (replay)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("new_map"), std::string::npos) << r.output;
  r = cli("compare " + replay + " " + replay + " --format json --reps 200");  // a run against itself: no difference
  EXPECT_EQ(r.code, 0) << r.output;
  const osil::json c = osil::json::parse(r.output);
  ASSERT_FALSE(c["entries"].empty());
  for (const osil::json& e : c["entries"]) {
    EXPECT_EQ(e["difference"]["mean"].get<double>(), 0.0);
    EXPECT_EQ(e["won"].get<int>() + e["lost"].get<int>(), 0);
  }
  // A folder holding both learners cannot be paired seed by seed.
  const std::string both = tmp("cmp-both");
  fs::remove_all(both);
  fs::create_directories(both);
  fs::copy(replay, both + "/a", fs::copy_options::recursive);
  fs::copy(match, both + "/b", fs::copy_options::recursive);
  r = cli("compare " + both + " " + match);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_EQ(lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("two runs of"), std::string::npos) << r.output;
  EXPECT_EQ(cli("compare /nonexistent " + match).code, 2);
}

TEST(Cli, RenderWritesSvgAndPng) {
  for (const char* ext : {"svg", "png"}) {
    const std::string f = tmp(std::string("fig.") + ext);
    const Result r =
        cli("render --setting single-map/obstacles/coords --budget smoke --demo 2 --learner match --step 3 --out " + f);
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_GT(fs::file_size(f), 1000u);
  }
  EXPECT_EQ(cli("render --setting single-map/obstacles/coords --budget smoke --demo 2 --out " + tmp("fig.gif")).code,
            2);
  // MuJoCo's rendered view of the demo beside a rollout, as frames and a video; VPAM has none.
  const std::string paths = tmp("reach.png"), video = tmp("reach.mp4");
  const Result scene =
      cli("render --suite gymnasium --setting reacher/disturbance --budget smoke --demo 1 --learner match "
          "--scene-frames 0,20 --video " +
          video + " --out " + paths);
  EXPECT_EQ(scene.code, 0) << scene.output;
  EXPECT_GT(fs::file_size(tmp("reach-scene-0.png")), 1000u);
  EXPECT_GT(fs::file_size(tmp("reach-scene-20.png")), 1000u);
  EXPECT_GT(fs::file_size(video), 1000u);
  EXPECT_EQ(cli("render --setting single-map/obstacles/coords --budget smoke --demo 2 --scene-frames 3 --out " +
                tmp("maze.png"))
                .code,
            2);
  EXPECT_EQ(cli("render --suite gymnasium --setting reacher/disturbance --budget smoke --demo 1 --video " +
                tmp("reach.gif") + " --out " + paths)
                .code,
            2);
}

TEST(Cli, PlanListsCellsInAStableOrder) {
  const Result a = cli("plan --learner replay --seeds 2"), b = cli("plan --learner replay --seeds 2");
  EXPECT_EQ(a.code, 0);
  EXPECT_EQ(a.output, b.output);
  EXPECT_EQ(lines(a.output), 16);  // 8 settings x 2 seeds
}

TEST(Cli, DdtTrainsAndScoresAtSmokeSize) {
  const std::string out = tmp("ddt");
  fs::remove_all(out);
  const Result r =
      cli("run --learner ddt --setting single-map/obstacles/coords --budget smoke --seeds 1 --quiet --out " + out);
  EXPECT_EQ(r.code, 0) << r.output;
  const std::string cell = out + "/vpam/single-map/obstacles/coords/ddt@smoke/seed_0";
  EXPECT_TRUE(fs::exists(cell + ".json"));
  EXPECT_TRUE(fs::exists(cell + ".model/actor.pt"));
  EXPECT_TRUE(fs::exists(cell + ".ckpt/state.json"));
  EXPECT_TRUE(fs::exists(cell + ".ckpt.curve.jsonl"));
  EXPECT_EQ(osil::read_file(cell + ".curve.jsonl"),
            osil::read_file(cell + ".ckpt.curve.jsonl"));  // the finished run's curve
  // The run file records what training cost (the learner's own counts), apart from the evaluation's steps.
  const osil::json run = osil::read_json_file(cell + ".json");
  EXPECT_GT(run["timing"]["updates"].get<long>(), 0);
  EXPECT_GT(run["timing"]["env_steps"].get<long>(), 0);
  EXPECT_GT(run["timing"]["eval_env_steps"].get<long>(), 0);
  EXPECT_EQ(run["timing"]["training"]["updates"], run["timing"]["updates"]);
  // Its learning curve, as a table and a figure; bad flags write nothing.
  const Result table = cli("curves smoke=" + out + " --x updates --grid 5");
  EXPECT_EQ(table.code, 0) << table.output;
  EXPECT_NE(table.output.find("smoke"), std::string::npos) << table.output;
  EXPECT_NE(table.output.find("val_success"), std::string::npos) << table.output;
  const std::string fig = tmp("curves.svg");
  fs::remove(fig);
  EXPECT_EQ(cli("curves " + out + " --format md --out " + fig).code, 0);
  EXPECT_GT(fs::file_size(fig), 1000u);
  for (const std::string& bad :
       {std::string(" --format xml --out ") + tmp("c2.svg"), std::string(" --out ") + tmp("c2.gif"),
        std::string(" --metric nosuch --out ") + tmp("c2.svg")}) {
    const Result r = cli("curves " + out + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.output;
    EXPECT_EQ(lines(r.output), 1) << r.output;
  }
  EXPECT_FALSE(fs::exists(tmp("c2.svg")));
  EXPECT_FALSE(fs::exists(tmp("c2.gif")));
  const Result img =
      cli("render --setting single-map/obstacles/coords --budget smoke --demo 1 --learner ddt --attention --model " +
          cell + ".model --out " + tmp("att.svg"));
  EXPECT_EQ(img.code, 0) << img.output;
  // The critic's action values along the rollout come from the training checkpoint; a model folder has no critic.
  const std::string csv = tmp("q.csv");
  const Result probe =
      cli("render --setting single-map/obstacles/coords --budget smoke --demo 1 --learner ddt --model " + cell +
          ".ckpt --q-probe " + csv + " --out " + tmp("q.svg"));
  EXPECT_EQ(probe.code, 0) << probe.output;
  std::ifstream in(csv);
  std::string header, row;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("step,x,y,", 0), 0u) << header;
  EXPECT_NE(header.find("q_best"), std::string::npos) << header;
  EXPECT_NE(header.find("nearest_demo_dist"), std::string::npos) << header;
  ASSERT_TRUE(static_cast<bool>(std::getline(in, row)));
  EXPECT_EQ(row.rfind("0,", 0), 0u) << row;
  const Result no_critic =
      cli("render --setting single-map/obstacles/coords --budget smoke --demo 1 --learner ddt "
          "--model " +
          cell + ".model --q-probe " + tmp("q2.csv") + " --out " + tmp("q2.svg"));
  EXPECT_EQ(no_critic.code, 2);
  EXPECT_NE(no_critic.output.find("no critic"), std::string::npos) << no_critic.output;

  // run --model re-scores the trained model without training: with the same (deterministic) evaluation it gives the
  // trained run's episodes exactly; with eval_policy=sample, seeded samples, the same on a rerun and recorded.
  const std::string base = "run --learner ddt --setting single-map/obstacles/coords --budget smoke --quiet ";
  const std::string rescored = tmp("ddt-rescored"), sampled = tmp("ddt-sampled"), sampled2 = tmp("ddt-sampled2");
  for (const std::string& d : {rescored, sampled, sampled2}) fs::remove_all(d);
  const std::string tail = "/vpam/single-map/obstacles/coords/ddt@smoke/seed_0.json";
  ASSERT_EQ(cli(base + "--seeds 1 --model " + cell + ".model --out " + rescored).code, 0);
  const osil::json again = osil::read_json_file(rescored + tail);
  EXPECT_EQ(again["episodes"], run["episodes"]);
  EXPECT_EQ(again["spec"]["model"]["path"], cell + ".model");
  EXPECT_EQ(again["protocol"]["actions"], "deterministic");
  EXPECT_FALSE(fs::exists(rescored + "/vpam/single-map/obstacles/coords/ddt@smoke/seed_0.model"));  // nothing trained
  for (const std::string& d : {sampled, sampled2}) {
    const Result s = cli(base + "--seeds 1 --model " + cell + ".ckpt --learner-option eval_policy=sample --out " + d);
    ASSERT_EQ(s.code, 0) << s.output;
  }
  const osil::json s1 = osil::read_json_file(sampled + tail), s2 = osil::read_json_file(sampled2 + tail);
  EXPECT_EQ(s1["episodes"], s2["episodes"]);
  EXPECT_EQ(s1["protocol"]["actions"].get<std::string>().rfind("policy samples", 0), 0u);
  const osil::json schema =
      osil::read_json_file(std::string(OSIL_SOURCE_DIR_FOR_TESTS) + "/docs/schema/run.schema.json");
  EXPECT_EQ(osil::metrics::validate_schema(s1, schema), std::vector<std::string>{});
  EXPECT_EQ(s1["spec"]["model"]["env_steps"], run["timing"]["env_steps"]);
  // --model with more than one cell, or a missing folder, is refused before anything is written.
  const std::string refused = tmp("ddt-refused");
  fs::remove_all(refused);
  EXPECT_EQ(cli(base + "--seeds 2 --model " + cell + ".model --out " + refused).code, 2);
  EXPECT_EQ(cli(base + "--seeds 1 --model " + tmp("no-such-model") + " --out " + refused).code, 2);
  EXPECT_EQ(cli(base + "--seeds 1 --model " + cell + ".model --learner-option eval_policy=noisy --out " + refused).code,
            2);
  EXPECT_FALSE(fs::exists(refused));
}

TEST(Cli, MujocoSuitesRunThroughTheSameRunner) {
  const Result list = cli("list");
  for (const char* s : {"gymnasium", "reacher/disturbance", "metaworld", "pick-place-hole/no-disturbance"})
    EXPECT_NE(list.output.find(s), std::string::npos) << s;
  const std::string out = tmp("mujoco");
  fs::remove_all(out);
  Result r =
      cli("run --suite metaworld --setting sweep/disturbance --learner replay --budget smoke --seeds 1 --quiet --out " +
          out);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out + "/metaworld/sweep/disturbance/replay@smoke/seed_0.json"));
  // DDT on other observation and action sizes than VPAM's (10 and 2 -> Pusher's 23 and 7), with the same code.
  r = cli(
      "run --suite gymnasium --setting pusher/no-disturbance --learner ddt --budget smoke --seeds 1 --quiet --out " +
      out);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out + "/gymnasium/pusher/no-disturbance/ddt@smoke/seed_0.model/actor.pt"));
  // Its attention over demo steps along a rollout, a third panel beside the two views (a PNG's width is bytes
  // 16-19 of its header, big-endian); a learner without attention, or no learner, is refused.
  const std::string att = tmp("pusher-att.png"), plain = tmp("pusher.png");
  const std::string pusher = "render --suite gymnasium --setting pusher/no-disturbance --budget smoke --demo 1 ";
  const std::string model = " --model " + out + "/gymnasium/pusher/no-disturbance/ddt@smoke/seed_0.model";
  EXPECT_EQ(cli(pusher + "--learner ddt --attention" + model + " --out " + att).code, 0);
  EXPECT_EQ(cli(pusher + "--learner ddt" + model + " --out " + plain).code, 0);
  const auto png_width = [](const std::string& f) {
    std::ifstream in(f, std::ios::binary);
    unsigned char h[24] = {};
    in.read(reinterpret_cast<char*>(h), sizeof h);
    return (h[16] << 24) | (h[17] << 16) | (h[18] << 8) | h[19];
  };
  EXPECT_GT(png_width(att), png_width(plain) * 4 / 3);
  EXPECT_EQ(cli(pusher + "--learner match --attention --out " + tmp("pusher-match-att.png")).code, 2);
  EXPECT_EQ(cli(pusher + "--attention --out " + tmp("pusher-none-att.png")).code, 2);
  const std::string png = tmp("mw.png");
  r = cli("render --suite metaworld --setting shelf-place/disturbance --budget smoke --demo 2 --learner match --out " +
          png);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_GT(fs::file_size(png), 1000u);
  EXPECT_EQ(cli("run --suite metaworld --setting sweep/often --learner replay --budget smoke").code, 2);
  EXPECT_EQ(cli("render --suite metaworld --setting sweep/no-disturbance --budget smoke --demo 99 --out " + png).code,
            2);
}

TEST(Cli, PluginLearnerRunsThroughTheCli) {
  const std::string out = tmp("plugin");
  fs::remove_all(out);
  Result r = cli(std::string("--plugin ") + OSIL_TEST_PLUGIN_PATH + " list");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("tiny-straight"), std::string::npos);
  r = cli(
      std::string("--plugin ") + OSIL_TEST_PLUGIN_PATH +
      " run --learner tiny-straight --setting single-map/no-obstacles/coords --budget smoke --seeds 1 --quiet --out " +
      out);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out + "/vpam/single-map/no-obstacles/coords/tiny-straight@smoke/seed_0.json"));
  r = cli("--plugin /nonexistent/libnothing.so list");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.output), 1);
  r = cli(std::string("--plugin ") + OSIL_CLI_PATH + " list");  // not a shared library
  EXPECT_EQ(r.code, 2);
}

// The learned baselines train and score through the unchanged runner, and `list --options` shows each learner's
// own options; one of them, built as a plugin on the kit, runs as an outside learner would.
TEST(Cli, LearnedBaselinesTrainAndScoreAtSmokeSize) {
  const std::string small =
      " --setting single-map/no-obstacles/coords --budget smoke --seeds 1 --quiet "
      "--learner-option env_steps=500 --learner-option d_model=16 --learner-option ff=32";
  for (const char* name : {"dcrl", "cbmrl", "trans4osil"}) {
    SCOPED_TRACE(name);
    const std::string out = tmp(std::string("learned-") + name);
    Result r = cli(std::string("run --learner ") + name + small + " --out " + out);
    EXPECT_EQ(r.code, 0) << r.output;
    const std::string run = out + "/vpam/single-map/no-obstacles/coords/" + name + "@smoke/seed_0.json";
    ASSERT_TRUE(fs::exists(run)) << r.output;
    const osil::json j = osil::read_json_file(run);
    EXPECT_EQ(j["spec"]["learner_config"]["method"], name);
    r = cli(std::string("list --options ") + name);
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.output.find("env_steps"), std::string::npos);
    EXPECT_EQ(r.output.find("position_prior"), std::string::npos) << r.output;  // DDT's own
  }
  EXPECT_NE(cli("list --options ddt").output.find("position_prior"), std::string::npos);
  // The same learners on a MuJoCo suite (other observation and action sizes), through the same runner.
  const std::string mj = tmp("learned-mujoco");
  const Result on_mujoco =
      cli("run --suite gymnasium --setting reacher/disturbance --learner dcrl --budget smoke "
          "--seeds 1 --quiet --learner-option env_steps=400 --out " +
          mj);
  EXPECT_EQ(on_mujoco.code, 0) << on_mujoco.output;
  EXPECT_TRUE(fs::exists(mj + "/gymnasium/reacher/disturbance/dcrl@smoke/seed_0.json")) << on_mujoco.output;
  const std::string out = tmp("kit-plugin");
  const Result r = cli(std::string("--plugin ") + OSIL_TEST_KIT_PLUGIN_PATH + " run --learner dcrl-plugin" + small +
                       " --out " + out);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out + "/vpam/single-map/no-obstacles/coords/dcrl-plugin@smoke/seed_0.json")) << r.output;
}

}  // namespace

// A campaign as a lab would run one: a plan file of two learners, two workers, the leaderboard page from the results.
TEST(Cli, CampaignRunsAPlanWithTwoWorkersAndThePageShowsIt) {
  const std::string out = tmp("campaign");
  fs::remove_all(out);
  const std::string plan = out + "/plans/c.plan.json";
  const std::string common = " --budget smoke --out " + out + " --write " + plan;
  ASSERT_EQ(cli("plan --learner replay --setting single-map/no-obstacles/coords --setting single-map/obstacles/coords "
                "--seeds 2 --description test" +
                common)
                .code,
            0);
  ASSERT_EQ(cli("plan --learner ddt --setting single-map/obstacles/coords --seeds 1" + common).code, 0);
  ASSERT_EQ(cli("plan --learner match --setting single-map/obstacles/coords --seeds 1 --first-seed 5" + common).code,
            0);
  // Flags that choose cells have no place beside --plan.
  for (const std::string bad : {" --setting single-map/obstacles/coords", " --learner ddt", " --budget quick"}) {
    const Result r = cli("run --plan " + plan + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.output;
    EXPECT_EQ(lines(r.output), 1) << r.output;
  }
  Result dry = cli("run --plan " + plan + " --dry-run");
  EXPECT_EQ(dry.code, 0);
  EXPECT_EQ(lines(dry.output), 6) << dry.output;
  // Run all but match's cell: remove it from the plan for the run, keep it in the committed plan.
  osil::json partial = osil::read_json_file(plan);
  partial["cells"].erase(partial["cells"].size() - 1);
  const std::string run_plan = out + "/run.plan.json";
  osil::write_json_file(run_plan, partial);
  // A worker (what --jobs starts) leaves the leaderboard to its parent, which writes it once.
  const std::string solo = tmp("worker");
  fs::remove_all(solo);
  const std::string one =
      "run --learner replay --setting single-map/no-obstacles/coords --budget smoke --seeds 1 "
      "--quiet --out " +
      solo;
  ASSERT_EQ(cli(one + " --worker").code, 0);
  EXPECT_TRUE(fs::exists(solo + "/vpam/single-map/no-obstacles/coords/replay@smoke/seed_0.json"));
  EXPECT_FALSE(fs::exists(solo + "/leaderboard.json"));
  ASSERT_EQ(cli(one).code, 0);
  EXPECT_TRUE(fs::exists(solo + "/leaderboard.json"));
  const Result r = cli("run --plan " + run_plan + " --jobs 2 --quiet");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out + "/leaderboard.json"));
  dry = cli("run --plan " + run_plan + " --dry-run");
  EXPECT_EQ(lines(dry.output), 0) << dry.output;
  EXPECT_TRUE(fs::exists(out + "/vpam/single-map/obstacles/coords/ddt@smoke/seed_0.curve.jsonl"));
  EXPECT_FALSE(fs::exists(out + "/vpam/single-map/obstacles/coords/ddt@smoke/seed_0.claim"));

  // The leaderboard lists the planned cell still missing; the page shows every learner and setting and the figures.
  const Result md = cli("leaderboard " + out + "/vpam " + out + "/plans --format md --reps 200");
  EXPECT_NE(md.output.find("Missing cells (planned, no result yet): 1"), std::string::npos) << md.output;
  // Named by its row, budget included, as the tables name it.
  EXPECT_NE(md.output.find("vpam single-map/obstacles/coords match@smoke seed 5"), std::string::npos) << md.output;
  const std::string figures = out + "/figures", page = out + "/page.html";
  const Result html = cli("leaderboard " + out + "/vpam " + out + "/plans --format html --reps 200 --figures " +
                          figures + " > " + page);
  ASSERT_EQ(html.code, 0) << html.output;
  EXPECT_GT(fs::file_size(figures + "/vpam-single-map-coords-bars.svg"), 1000u);
  EXPECT_GT(fs::file_size(figures + "/vpam-single-map-obstacles-coords-smoke-curves.svg"), 1000u);
  const std::string text = osil::read_file(page);
  for (const char* s : {"replay", "ddt", "single-map/obstacles/coords", "single-map/no-obstacles/coords",
                        "Missing cells", "data:image/svg+xml;base64,"})
    EXPECT_NE(text.find(s), std::string::npos) << s;
  EXPECT_EQ(cli("leaderboard " + out + "/vpam --format pdf").code, 2);
  // In a real browser: it loads from disk, every figure decodes, no console error.
  const std::string check = std::string(OSIL_SOURCE_DIR_FOR_TESTS) + "/scripts/check-leaderboard-html.sh " + page +
                            " replay ddt single-map/obstacles/coords single-map/no-obstacles/coords";
  const int status = std::system((check + " > " + out + "/check.log 2>&1").c_str());
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 0) << osil::read_file(out + "/check.log");
}

namespace {

// Every file under `dir` with its bytes, and the names of leftovers (temporaries, claims) that must not remain.
std::map<std::string, std::string> files_under(const std::string& dir, std::vector<std::string>* leftovers) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string name = e.path().filename().string();
    if (name.find(".tmp") != std::string::npos || name.find(".claim") != std::string::npos)
      leftovers->push_back(e.path().string());
    files[e.path().string()] = osil::read_file(e.path().string());
  }
  return files;
}

const char* kFourCells =
    "run --suite vpam --learner match --setting single-map/no-obstacles/coords --seeds 4 --budget smoke";

}  // namespace

// Two `run` commands on one output folder at once: each cell is run by one of them, no file is torn, and the
// result verifies.
TEST(Cli, TwoRunsOnOneFolderShareTheCellsWithoutTearingAFile) {
  const std::string d = tmp("two-writers");
  fs::remove_all(d);
  const std::string cmd = std::string(OSIL_CLI_PATH) + " " + kFourCells + " --out " + d;
  const std::string both = "(" + cmd + " > " + d + ".a.log 2>&1 & " + cmd + " > " + d + ".b.log 2>&1; wait)";
  fs::create_directories(d);
  ASSERT_EQ(std::system(both.c_str()), 0);
  const std::string logs = osil::read_file(d + ".a.log") + osil::read_file(d + ".b.log");
  std::vector<std::string> leftovers;
  files_under(d, &leftovers);
  EXPECT_EQ(leftovers, std::vector<std::string>{});
  for (int seed = 0; seed < 4; ++seed)
    EXPECT_TRUE(
        fs::exists(d + "/vpam/single-map/no-obstacles/coords/match@smoke/seed_" + std::to_string(seed) + ".json"))
        << logs;
  const Result v = cli("verify " + d + " --no-datasets");
  EXPECT_EQ(v.code, 0) << v.output << logs;
  // Each process reports how many cells it ran itself: together, each cell once.
  int ran = 0;
  for (size_t at = logs.find("4 cells: "); at != std::string::npos; at = logs.find("4 cells: ", at + 1))
    ran += std::stoi(logs.substr(at + 9));
  EXPECT_EQ(ran, 4) << logs;
}

// A full disk (a file-size limit stands in for it: no privileges needed) and a read-only folder: a clear error, the
// good files left as they were, no temporary left behind; the next run with room completes.
TEST(Cli, AFullDiskOrAReadOnlyFolderIsAClearErrorAndLosesNothing) {
  const std::string d = tmp("full-disk");
  fs::remove_all(d);
  const std::string two =
      "run --suite vpam --learner match --setting single-map/no-obstacles/coords --seeds 2 --budget smoke --out " + d;
  ASSERT_EQ(cli(two).code, 0);
  std::vector<std::string> leftovers;
  const auto before = files_under(d, &leftovers);
  // ulimit -f counts 1024-byte blocks; a run file is several kB. SIGXFSZ ignored: the write fails with EFBIG.
  const std::string limited =
      "sh -c \"trap '' XFSZ; ulimit -f 4; " + std::string(OSIL_CLI_PATH) + " " + kFourCells + " --out " + d + "\" 2>&1";
  FILE* p = ::popen(limited.c_str(), "r");
  std::string out;
  std::array<char, 512> buf;
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = ::pclose(p);
  ASSERT_TRUE(WIFEXITED(status)) << out;
  EXPECT_EQ(WEXITSTATUS(status), 2) << out;
  EXPECT_NE(out.find("cannot write"), std::string::npos) << out;
  leftovers.clear();
  const auto after = files_under(d, &leftovers);
  EXPECT_EQ(leftovers, std::vector<std::string>{});
  for (const auto& [path, bytes] : before) {
    if (path.find("seed_") == std::string::npos) continue;  // run files stand; summaries may be rewritten
    ASSERT_TRUE(after.count(path)) << path;
    EXPECT_EQ(after.at(path), bytes) << path;
  }
  const Result r = cli(std::string(kFourCells) + " --out " + d);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(d + "/vpam/single-map/no-obstacles/coords/match@smoke/seed_3.json"));

  // Read-only: permissions do not bind root, so this part runs as another user only (scripts/check-disk-faults.sh
  // mounts a real read-only and a real full file system).
  if (::geteuid() == 0) return;
  const std::string ro = tmp("read-only");
  fs::remove_all(ro);
  fs::create_directories(ro);
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
  const Result w = cli(std::string(kFourCells) + " --out " + ro);
  fs::permissions(ro, fs::perms::owner_all);
  EXPECT_EQ(w.code, 2) << w.output;
  EXPECT_NE(w.output.find("cannot"), std::string::npos) << w.output;
}
