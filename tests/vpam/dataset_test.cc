// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "suites/core/error.h"
#include "suites/vpam/vpam_suite.h"

namespace osil::vpam {
namespace {

std::string temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("osil-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

TEST(Dataset, SameSeedSameBytesOtherSeedOtherBytes) {
  const VpamConfig c = parse_setting("multi-map/obstacles/no-coords");
  const std::string a = dataset_to_json(generate_dataset(c, 4, "smoke")).dump();
  const std::string b = dataset_to_json(generate_dataset(c, 4, "smoke")).dump();
  const std::string other = dataset_to_json(generate_dataset(c, 5, "smoke")).dump();
  EXPECT_EQ(a, b);
  EXPECT_NE(a, other);
}

// Golden checksums of the default datasets. A change means every published result was made on other demos:
// bump the expert version and say so in docs/fidelity.md.
TEST(Dataset, GoldenChecksums) {
  EXPECT_EQ(dataset_to_json(generate_dataset(parse_setting("single-map/no-obstacles/coords"), 0, "full"))["checksum"],
            "2ab14640ef48c1eb");
  EXPECT_EQ(dataset_to_json(generate_dataset(parse_setting("multi-map/obstacles/no-coords"), 0, "smoke"))["checksum"],
            "68d38f44ac47c008");
}

TEST(Dataset, PaperSizedSplits) {
  const Dataset single = generate_dataset(parse_setting("single-map/obstacles/coords"), 0, "full");
  const size_t n = single.demos.size();
  EXPECT_EQ(single.splits.at("seen").size(), static_cast<size_t>(0.9 * n));
  EXPECT_EQ(single.splits.at("seen").size() + single.splits.at("new_demo").size(), n);
  EXPECT_EQ(single.splits.count("new_map"), 0u);
  const Dataset multi = generate_dataset(parse_setting("multi-map/obstacles/coords"), 0, "full");
  EXPECT_EQ(multi.worlds.size(), 250u);
  EXPECT_EQ(multi.splits.at("seen").size(), 2160u);
  EXPECT_EQ(multi.splits.at("new_demo").size(), 240u);
  EXPECT_EQ(multi.splits.at("new_map").size(), 100u);
  for (int id : multi.splits.at("new_map")) EXPECT_GE(multi.demos[static_cast<size_t>(id)].variant.world, 240);
  for (int id : multi.splits.at("seen")) EXPECT_LT(multi.demos[static_cast<size_t>(id)].variant.world, 240);
}

TEST(Dataset, JsonAndCborRoundTrip) {
  const Dataset d = generate_dataset(parse_setting("single-map/obstacles/coords"), 0, "smoke");
  for (const char* name : {"rt.json", "rt.cbor"}) {
    const std::string p = temp_path(name);
    save_dataset(d, p);
    const Dataset back = load_dataset(p);
    EXPECT_EQ(dataset_to_json(back).dump(), dataset_to_json(d).dump()) << name;
    ASSERT_EQ(back.demos.size(), d.demos.size());
    EXPECT_EQ(back.demos[3].states, d.demos[3].states);  // floats survive exactly
  }
}

TEST(Dataset, TruncatedOrEditedFilesAreRefusedWithTheirName) {
  const Dataset d = generate_dataset(parse_setting("single-map/obstacles/coords"), 0, "smoke");
  const std::string p = temp_path("bad.json");
  save_dataset(d, p);
  std::string bytes;
  {
    std::ifstream in(p);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  {
    std::ofstream out(p, std::ios::trunc);
    out << bytes.substr(0, bytes.size() / 2);
  }
  try {
    load_dataset(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos);
  }
  json j = dataset_to_json(d);
  j["demos"][0]["states"][0][0] = 99.0;  // edited content: checksum mismatch
  EXPECT_THROW(dataset_from_json(j, "edited"), InputError);
  j = dataset_to_json(d);
  j["demos"][0]["states"][0].erase(0);  // a row one number short
  j.erase("checksum");
  j["checksum"] = dataset_checksum(j);
  try {
    dataset_from_json(j, "short-row");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("demos[0].states[0]"), std::string::npos) << e.what();
  }
}

TEST(Dataset, SuiteRefusesADatasetOfAnotherSetting) {
  VpamSuite suite;
  const Dataset coords = suite.generate_dataset("single-map/obstacles/coords", 0, "smoke");
  EXPECT_NO_THROW(suite.validate_dataset(coords, "single-map/no-obstacles/coords:ray_length=5"));
  EXPECT_THROW(suite.validate_dataset(coords, "single-map/obstacles/no-coords"), InputError);  // dims
  EXPECT_THROW(suite.validate_dataset(coords, "multi-map/obstacles/coords"), InputError);      // map type
  EXPECT_THROW(suite.validate_dataset(coords, "single-map/no-obstacles/coords"), InputError);  // ray length 1.5
}

}  // namespace
}  // namespace osil::vpam
