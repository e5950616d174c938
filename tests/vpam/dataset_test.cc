// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <set>

#include "suites/core/error.h"
#include "suites/core/io.h"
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
            "d1d5c0308ae91c43");
  EXPECT_EQ(dataset_to_json(generate_dataset(parse_setting("multi-map/obstacles/no-coords"), 0, "smoke"))["checksum"],
            "f039938885897d06");
}

TEST(Dataset, PaperSizedSplits) {
  const Dataset single = generate_dataset(parse_setting("single-map/obstacles/coords"), 0, "full");
  const size_t n = single.demos.size();
  // new_demo: the paper's 10%; val_demo as many, from the training side.
  const size_t test = n - static_cast<size_t>(0.9 * n);
  EXPECT_EQ(single.splits.at("new_demo").size(), test);
  EXPECT_EQ(single.splits.at("val_demo").size(), test);
  EXPECT_EQ(single.splits.at("seen").size(), n - 2 * test);
  EXPECT_EQ(single.splits.count("new_map"), 0u);
  EXPECT_EQ(single.splits.count("val_map"), 0u);
  const Dataset multi = generate_dataset(parse_setting("multi-map/obstacles/coords"), 0, "full");
  EXPECT_EQ(multi.worlds.size(), 260u);
  EXPECT_EQ(multi.splits.at("seen").size(), 2160u);
  EXPECT_EQ(multi.splits.at("new_demo").size(), 240u);
  EXPECT_EQ(multi.splits.at("new_map").size(), 100u);
  EXPECT_EQ(multi.splits.at("val_demo").size(), 240u);
  EXPECT_EQ(multi.splits.at("val_map").size(), 100u);
  const auto world = [&](int id) { return multi.demos[static_cast<size_t>(id)].variant.world; };
  for (int id : multi.splits.at("new_map")) EXPECT_TRUE(world(id) >= 240 && world(id) < 250);
  for (int id : multi.splits.at("val_map")) EXPECT_GE(world(id), 250);
  for (const char* split : {"seen", "new_demo", "val_demo"})
    for (int id : multi.splits.at(split)) EXPECT_LT(world(id), 240) << split;
  // One val goal on every training map, none a goal of another split of that map.
  std::set<std::pair<int, std::vector<double>>> goals;
  for (const auto& [name, ids] : multi.splits)
    for (int id : ids)
      EXPECT_TRUE(goals.insert({world(id), multi.demos[static_cast<size_t>(id)].variant.params}).second);
  std::set<int> val_worlds;
  for (int id : multi.splits.at("val_demo")) val_worlds.insert(world(id));
  EXPECT_EQ(val_worlds.size(), 240u);
}

// The val splits are added without touching the test splits: every new_demo / new_map demo is the one the same
// generator gives with no val split (val_maps=0 and no val goal, as before the val splits existed).
TEST(Dataset, ValSplitsLeaveTheTestSplitsAsTheyWere) {
  for (const char* setting : {"single-map/obstacles/coords", "multi-map/obstacles/no-coords"}) {
    VpamConfig without = parse_setting(std::string(setting) + ":val_maps=0");
    without.val_demos_per_map = 0;
    without.seen_share = 0.9;
    const Dataset a = generate_dataset(parse_setting(setting), 0, "smoke");
    const Dataset b = generate_dataset(without, 0, "smoke");
    for (const char* split : {"new_demo", "new_map"}) {
      SCOPED_TRACE(std::string(setting) + " " + split);
      const auto x = a.split(split), y = b.split(split);
      ASSERT_EQ(x.size(), y.size());
      for (size_t i = 0; i < x.size(); ++i) {
        EXPECT_EQ(x[i]->states, y[i]->states);
        EXPECT_EQ(x[i]->variant.params, y[i]->variant.params);
      }
    }
  }
}

// A dataset file whose splits share a demo is refused, naming both splits; so is an unknown split name.
TEST(Dataset, OverlappingSplitsAreRefused) {
  json j = dataset_to_json(generate_dataset(parse_setting("single-map/obstacles/coords"), 0, "smoke"));
  j["splits"]["val_demo"].push_back(j["splits"]["new_demo"][0]);
  j.erase("checksum");
  j["checksum"] = dataset_checksum(j);
  try {
    dataset_from_json(j, "overlap.json");
    FAIL() << "accepted a demo in two splits";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shares demo"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("new_demo"), std::string::npos) << e.what();
  }
  json k = dataset_to_json(generate_dataset(parse_setting("single-map/obstacles/coords"), 0, "smoke"));
  k["splits"]["test"] = json::array();
  k.erase("checksum");
  k["checksum"] = dataset_checksum(k);
  EXPECT_THROW(dataset_from_json(k, "unknown.json"), InputError);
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

// Sizes a file claims are believed only as far as its content bears them out: nothing is allocated for them first
// (an allocation failure would escape as std::bad_alloc or std::length_error, not as InputError).
TEST(Dataset, HugeClaimedSizesAreRefusedBeforeAnythingIsAllocated) {
  // A CBOR header announcing 10^12 demos, with none after it.
  std::vector<uint8_t> cbor = {0xA1, 0x65, 'd', 'e', 'm', 'o', 's', 0x9B};
  for (int shift = 56; shift >= 0; shift -= 8) cbor.push_back(static_cast<uint8_t>(1000000000000ull >> shift));
  const std::string p = temp_path("huge.cbor");
  {
    std::ofstream out(p, std::ios::binary);
    out.write(reinterpret_cast<const char*>(cbor.data()), static_cast<std::streamsize>(cbor.size()));
  }
  EXPECT_THROW(load_dataset(p), InputError);
  // A demo of 10^9 steps, a state of 10^15 numbers, and a length beyond an int, each with a valid checksum.
  const Dataset d = generate_dataset(parse_setting("single-map/obstacles/coords"), 0, "smoke");
  const auto refused = [&](const std::function<void(json&)>& edit, const std::string& needle) {
    json j = dataset_to_json(d);
    edit(j);
    j.erase("checksum");
    j["checksum"] = dataset_checksum(j);
    try {
      dataset_from_json(j, "huge");
      ADD_FAILURE() << "accepted: " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  // A CBOR text string that is not UTF-8 (found by fuzz_dataset): CBOR's reader takes it, JSON output cannot.
  json j = dataset_to_json(d);
  j["expert"] = std::string("\x8d\xff");
  const std::vector<uint8_t> bytes = json::to_cbor(j);
  const std::string bad_utf8 = temp_path("bad-utf8.cbor");
  {
    std::ofstream out(bad_utf8, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  EXPECT_THROW(load_dataset(bad_utf8), InputError);
  EXPECT_THROW(dataset_from_json(json::from_cbor(bytes), "bad-utf8"), InputError);
  // Arrays nested 100,000 deep (found by fuzz_dataset: nlohmann's CBOR reader recursed until the stack overflowed).
  for (const char* name : {"deep.cbor", "deep.json"}) {
    const std::string deep = temp_path(name);
    std::ofstream out(deep, std::ios::binary);
    out << (std::string(name) == "deep.cbor" ? std::string(100000, '\x81') + '\x01'
                                             : std::string(100000, '[') + std::string(100000, ']'));
    out.close();
    try {
      load_dataset(deep);
      ADD_FAILURE() << name << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("deeper than"), std::string::npos) << e.what();
    }
  }
  // Indefinite-length byte and text strings nested 100,000 deep (found by the hour-long fuzz_dataset: nlohmann's
  // reader recurses once per chunk, below the depth limit's reach). A chunked string of the right kind still reads.
  for (const char nested : {'\x5f', '\x7f'}) {
    const std::string deep = temp_path("chunks.cbor");
    write_file_atomic(deep, std::string(100000, nested));
    try {
      load_dataset(deep);
      ADD_FAILURE() << "nested indefinite strings were accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("indefinite-length"), std::string::npos) << e.what();
    }
  }
  const std::string chunked = temp_path("chunked.cbor");
  write_file_atomic(chunked, std::string("\xa1\x61\x61\x7f\x61x\x61y\xff", 9));  // {"a": "x" "y"}
  EXPECT_EQ(read_json_file(chunked), json({{"a", "xy"}}));
  refused([](json& j) { j["demos"][0]["length"] = 1000000000; }, "demos[0].states");
  refused([](json& j) { j["obs_dim"] = 1000000000000000ull; }, "demos[0].states[0]");
  refused([](json& j) { j["demos"][0]["length"] = 1ll << 40; }, "demos[0].length");
  refused([](json& j) { j["demos"][0]["world"] = 1ll << 40; }, "demos[0].world");
  refused([](json& j) { j["format_version"] = (1ll << 32) + Dataset::kFormatVersion; }, "format_version");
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
