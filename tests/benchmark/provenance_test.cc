// SPDX-License-Identifier: MIT
// The build-time record of the source commit (benchmark/cmake/build_info.cmake), run on a scratch git repository.
#include "benchmark/provenance.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

int sh(const std::string& cmd) { return std::system(("(" + cmd + ") > /dev/null 2>&1").c_str()); }

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class BuildInfo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("osil_build_info_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "repo" / "results");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs the script on `source`; returns the header it writes.
  std::string record(const fs::path& source) {
    const fs::path out = dir_ / "build_info.h";
    const std::string script = std::string(OSIL_SOURCE_DIR_FOR_TESTS) + "/benchmark/cmake/build_info.cmake";
    EXPECT_EQ(sh("cmake -DSOURCE_DIR=" + source.string() + " -DOUTPUT=" + out.string() + " -P " + script), 0);
    return slurp(out);
  }
  std::string git(const std::string& args) { return "git -C " + (dir_ / "repo").string() + " " + args; }

  fs::path dir_;
};

TEST_F(BuildInfo, RecordsTheCommitAndWhetherTrackedCodeDiffers) {
  const fs::path repo = dir_ / "repo";
  std::ofstream(repo / "code.cc") << "int x;\n";
  std::ofstream(repo / "results" / "run.json") << "{}\n";
  ASSERT_EQ(
      sh(git("init -q") + " && " + git("add .") + " && " + git("-c user.name=t -c user.email=t@t commit -q -m first")),
      0);
  const std::string head = [&] {
    const fs::path f = dir_ / "head";
    sh(git("rev-parse HEAD") + " > " + f.string());
    std::string s = slurp(f);
    while (!s.empty() && s.back() == '\n') s.pop_back();
    return s;
  }();
  ASSERT_EQ(head.size(), 40u);

  std::string h = record(repo);
  EXPECT_NE(h.find("#define OSIL_BUILD_COMMIT \"" + head + "\""), std::string::npos) << h;
  EXPECT_NE(h.find("#define OSIL_BUILD_DIRTY false"), std::string::npos) << h;

  // A run output changing is not a code change.
  std::ofstream(repo / "results" / "run.json") << "{\"x\": 1}\n";
  EXPECT_NE(record(repo).find("OSIL_BUILD_DIRTY false"), std::string::npos);

  // An untracked file is not either (build outputs, notes); an edited tracked source is.
  std::ofstream(repo / "notes.txt") << "scratch\n";
  EXPECT_NE(record(repo).find("OSIL_BUILD_DIRTY false"), std::string::npos);
  std::ofstream(repo / "code.cc") << "int y;\n";
  EXPECT_NE(record(repo).find("OSIL_BUILD_DIRTY true"), std::string::npos);
}

TEST_F(BuildInfo, OutsideAGitCheckoutTheCommitIsUnknown) {
  const std::string h = record(dir_ / "repo" / "results");
  // dir_ may sit inside some repository on a developer's machine; temp directories normally do not.
  if (sh("git -C " + (dir_ / "repo" / "results").string() + " rev-parse HEAD") == 0) GTEST_SKIP();
  EXPECT_NE(h.find("#define OSIL_BUILD_COMMIT \"unknown\""), std::string::npos) << h;
  EXPECT_NE(h.find("#define OSIL_BUILD_DIRTY false"), std::string::npos) << h;
}

TEST(Provenance, RecordsTheBuildsCommit) {
  const auto p = osil::provenance();
  const std::string commit = p["producer"]["git_commit"];
  EXPECT_TRUE(commit == "unknown" || commit.size() == 40u) << commit;
  EXPECT_EQ(commit, osil::git_commit());
}

}  // namespace
