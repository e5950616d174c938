// SPDX-License-Identifier: MIT
#include "metrics/schema.h"

#include <cmath>

namespace osil::metrics {
namespace {

bool has_type(const json& v, const std::string& t) {
  if (t == "object") return v.is_object();
  if (t == "array") return v.is_array();
  if (t == "string") return v.is_string();
  // JSON Schema: a number with a zero fractional part is an integer (1.0 is one).
  if (t == "integer")
    return v.is_number_integer() || (v.is_number_float() && std::floor(v.get<double>()) == v.get<double>());
  if (t == "number") return v.is_number();
  if (t == "boolean") return v.is_boolean();
  if (t == "null") return v.is_null();
  return false;
}

void check(const json& v, const json& s, const std::string& path, std::vector<std::string>& errors) {
  if (s.is_boolean()) {
    if (!s.get<bool>()) errors.push_back(path + ": not allowed");
    return;
  }
  if (s.contains("type")) {
    bool ok = false;
    if (s["type"].is_string())
      ok = has_type(v, s["type"]);
    else
      for (const json& t : s["type"]) ok |= has_type(v, t);
    if (!ok) {
      errors.push_back(path + ": expected " + s["type"].dump() + ", got " + v.type_name());
      return;
    }
  }
  if (s.contains("const") && v != s["const"]) errors.push_back(path + ": must be " + s["const"].dump());
  if (s.contains("enum")) {
    bool found = false;
    for (const json& e : s["enum"]) found |= v == e;
    if (!found) errors.push_back(path + ": must be one of " + s["enum"].dump());
  }
  if (v.is_number()) {
    if (s.contains("minimum") && v.get<double>() < s["minimum"].get<double>())
      errors.push_back(path + ": below minimum " + s["minimum"].dump());
    if (s.contains("maximum") && v.get<double>() > s["maximum"].get<double>())
      errors.push_back(path + ": above maximum " + s["maximum"].dump());
  }
  if (s.contains("anyOf")) {
    bool any = false;
    for (const json& branch : s["anyOf"]) {
      std::vector<std::string> branch_errors;
      check(v, branch, path, branch_errors);
      any |= branch_errors.empty();
    }
    if (!any) errors.push_back(path + ": matches none of the anyOf schemas");
  }
  if (v.is_object()) {
    if (s.contains("minProperties") && v.size() < s["minProperties"].get<size_t>())
      errors.push_back(path + ": fewer than " + s["minProperties"].dump() + " properties");
    if (s.contains("required"))
      for (const json& r : s["required"])
        if (!v.contains(r.get<std::string>()))
          errors.push_back(path + ": missing required field '" + r.get<std::string>() + "'");
    for (const auto& [key, value] : v.items()) {
      if (s.contains("properties") && s["properties"].contains(key)) {
        check(value, s["properties"][key], path + "." + key, errors);
      } else if (s.contains("additionalProperties")) {
        check(value, s["additionalProperties"], path + "." + key, errors);
      }
    }
  }
  if (v.is_array()) {
    if (s.contains("minItems") && v.size() < s["minItems"].get<size_t>())
      errors.push_back(path + ": fewer than " + s["minItems"].dump() + " items");
    if (s.contains("items"))
      for (size_t i = 0; i < v.size(); ++i) check(v[i], s["items"], path + "[" + std::to_string(i) + "]", errors);
  }
}

}  // namespace

std::vector<std::string> validate_schema(const json& document, const json& schema) {
  std::vector<std::string> errors;
  check(document, schema, "$", errors);
  return errors;
}

}  // namespace osil::metrics
