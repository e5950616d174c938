// SPDX-License-Identifier: MIT
// A small JSON Schema validator for the subset the osil-bench schemas use (docs/schema/*.json): type (one or a
// list), required, properties, additionalProperties (bool or schema), items, enum, const, minimum, maximum,
// minItems, minProperties, anyOf; pattern-free. tests/metrics/schema_test.cc holds it to the official
// JSON-Schema-Test-Suite's draft 2020-12 cases for those keywords. Enough to check run files and leaderboards against their published schema.
#pragma once

#include <string>
#include <vector>

#include "suites/core/io.h"

namespace osil::metrics {

/// Returns the violations ("$.spec.seed: expected integer"); empty when the document is valid.
std::vector<std::string> validate_schema(const json& document, const json& schema);

}  // namespace osil::metrics
