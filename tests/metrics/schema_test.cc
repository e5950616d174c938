// SPDX-License-Identifier: MIT
// The hand-written schema validator against the official JSON-Schema-Test-Suite (Debian's json-schema-test-suite,
// draft 7: the newest it ships; these keywords mean the same in draft 2020-12), for every keyword the osil-bench
// schemas use; and every committed run file against docs/schema/run.schema.json.
#include "metrics/schema.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

namespace osil::metrics {
namespace {

const char* kSuite = "/usr/share/json-schema-test-suite/tests/draft7";

// The keywords validate_schema implements, and annotations it may ignore.
bool supported(const json& schema) {
  if (schema.is_boolean()) return true;
  if (!schema.is_object()) return false;
  static const std::set<std::string> keywords = {"type",        "required", "properties",    "additionalProperties",
                                                 "items",       "enum",     "const",         "minimum",
                                                 "maximum",     "minItems", "minProperties", "anyOf",
                                                 "description", "title",    "default",       "$schema"};
  for (const auto& [k, v] : schema.items()) {
    if (!keywords.count(k)) return false;
    if (k == "properties") {
      for (const auto& [name, sub] : v.items())
        if (!supported(sub)) return false;
    } else if (k == "additionalProperties" || k == "items") {
      if (!supported(v)) return false;  // a tuple `items` (an array) is not supported
    } else if (k == "anyOf") {
      for (const json& sub : v)
        if (!supported(sub)) return false;
    }
  }
  return true;
}

TEST(Schema, AgreesWithTheOfficialTestSuiteOnItsKeywords) {
  ASSERT_TRUE(std::filesystem::is_directory(kSuite))
      << kSuite << " is missing: scripts/install-deps.sh installs json-schema-test-suite";
  int cases = 0, groups_skipped = 0;
  for (const char* keyword : {"type", "required", "properties", "additionalProperties", "items", "enum", "const",
                              "minimum", "maximum", "minItems", "minProperties", "anyOf", "boolean_schema"}) {
    const json file = read_json_file(std::string(kSuite) + "/" + keyword + ".json");
    for (const json& group : file) {
      if (!supported(group["schema"])) {
        ++groups_skipped;
        continue;
      }
      for (const json& t : group["tests"]) {
        ++cases;
        EXPECT_EQ(validate_schema(t["data"], group["schema"]).empty(), t["valid"].get<bool>())
            << keyword << ": " << group["description"].get<std::string>() << " / "
            << t["description"].get<std::string>();
      }
    }
  }
  RecordProperty("cases", cases);
  RecordProperty("groups_skipped", groups_skipped);
  EXPECT_GE(cases, 150);  // the suite's cases for these keywords, less the groups that use other keywords
}

TEST(Schema, EveryCommittedRunFileMatchesTheRunSchema) {
  const json schema = read_json_file(std::string(OSIL_SOURCE_DIR_FOR_TESTS) + "/docs/schema/run.schema.json");
  int files = 0;
  for (const auto& e :
       std::filesystem::recursive_directory_iterator(std::string(OSIL_SOURCE_DIR_FOR_TESTS) + "/results")) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file() || name.rfind("seed_", 0) != 0 || e.path().extension() != ".json") continue;
    const json r = read_json_file(e.path().string());
    // Schema version 1 (protocol 1, results/development/) predates this schema and has none of its own.
    if (r.value("kind", "") != "osil-bench-run" || r.value("schema_version", 0) != 2) continue;
    ++files;
    EXPECT_EQ(validate_schema(r, schema), std::vector<std::string>{}) << e.path();
  }
  EXPECT_GT(files, 100);
}

}  // namespace
}  // namespace osil::metrics
