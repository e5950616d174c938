// SPDX-License-Identifier: MIT
// The episode table's optional unstable column and the summary's unstable_rate.
#include "metrics/scores.h"

#include <gtest/gtest.h>

#include "suites/core/error.h"

namespace osil::metrics {
namespace {

std::vector<EpisodeRecord> two_episodes() {
  EpisodeRecord ok, dead;
  ok.split = dead.split = "seen";
  ok.seed = 1, dead.seed = 2, dead.episode = 1;
  ok.success = true, ok.steps = 10, ok.ret = 1;
  dead.death = true, dead.steps = 4, dead.ret = -1;
  return {ok, dead};
}

TEST(Scores, AnUnstableEpisodeAddsItsColumnAndRateAndOthersLeaveTablesAsTheyWere) {
  std::vector<EpisodeRecord> eps = two_episodes();
  const json plain = episodes_to_json(eps);
  EXPECT_FALSE(plain.contains("unstable"));  // tables without a blow-up are the ones older files hold
  EXPECT_FALSE(summarize(eps)["seen"]["all"].contains("unstable_rate"));
  EXPECT_FALSE(episodes_from_json(plain).at(1).unstable);

  eps[1].unstable = true;
  const json table = episodes_to_json(eps);
  ASSERT_TRUE(table.contains("unstable"));
  EXPECT_EQ(table["unstable"], json::array({0, 1}));
  const json s = summarize(eps)["seen"]["all"];
  EXPECT_DOUBLE_EQ(s["unstable_rate"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(s["death_rate"].get<double>(), 0.5);  // a blow-up is a death, not a category beside it
  EXPECT_EQ(episodes_to_json(episodes_from_json(table)), table);

  json bad = table;
  bad["unstable"] = json::array({0, 1, 0});
  EXPECT_THROW(episodes_from_json(bad), InputError);
  bad["unstable"] = json::array({0, 2});
  EXPECT_THROW(episodes_from_json(bad), InputError);
  bad["unstable"] = json::array({1, 0});  // the successful episode cannot have blown up
  EXPECT_THROW(episodes_from_json(bad), InputError);
}

}  // namespace
}  // namespace osil::metrics
