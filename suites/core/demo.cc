// SPDX-License-Identifier: MIT
#include "suites/core/demo.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "suites/core/error.h"
#include "suites/core/rng.h"

namespace osil {
namespace {

constexpr const char* kFormatName = "osil-bench-dataset";

// The shortest decimal that parses back to the same float, as a double: keeps files small and exact.
double compact(float f) {
  char buf[32];
  for (int precision = 6; precision <= 9; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, static_cast<double>(f));
    const double d = std::strtod(buf, nullptr);
    if (static_cast<float>(d) == f) return d;
  }
  return static_cast<double>(f);
}

json rows(const std::vector<float>& flat, size_t width) {
  json out = json::array();
  for (size_t r = 0; width && r < flat.size() / width; ++r) {
    json row = json::array();
    for (size_t c = 0; c < width; ++c) row.push_back(compact(flat[r * width + c]));
    out.push_back(std::move(row));
  }
  return out;
}

json rows(const std::vector<double>& flat, size_t width) {
  json out = json::array();
  for (size_t r = 0; width && r < flat.size() / width; ++r) {
    out.push_back(json(std::vector<double>(flat.begin() + r * width, flat.begin() + (r + 1) * width)));
  }
  return out;
}

[[noreturn]] void bad(const std::string& source, const std::string& field, const std::string& what) {
  throw InputError("dataset '" + source + "': field '" + field + "' " + what);
}

const json& field(const json& j, const char* key, json::value_t type, const std::string& source,
                  const std::string& where) {
  if (!j.is_object() || !j.contains(key)) bad(source, where + key, "is missing");
  const json& v = j.at(key);
  const bool ok = v.type() == type || (type == json::value_t::number_float && v.is_number()) ||
                  (type == json::value_t::number_unsigned && v.is_number_unsigned()) ||
                  (type == json::value_t::number_integer && v.is_number_integer());
  if (!ok) bad(source, where + key, std::string("has type ") + v.type_name() + ", expected " + json(type).type_name());
  return v;
}

template <class T>
void read_rows(const json& arr, size_t rows_expected, size_t width, std::vector<T>& out, const std::string& source,
               const std::string& where) {
  if (!arr.is_array() || arr.size() != rows_expected)
    bad(source, where, "must be an array of " + std::to_string(rows_expected) + " rows");
  out.clear();
  // Reserve only what the file holds: a claimed width (obs_dim 10^15) is believed once a row has it.
  if (rows_expected > 0 && arr[0].is_array() && arr[0].size() == width) out.reserve(rows_expected * width);
  for (size_t r = 0; r < arr.size(); ++r) {
    const json& row = arr[r];
    if (!row.is_array() || row.size() != width)
      bad(source, where + "[" + std::to_string(r) + "]",
          "must have " + std::to_string(width) + " numbers (got " + std::to_string(row.is_array() ? row.size() : 0) +
              ")");
    for (const json& v : row) {
      if (!v.is_number()) bad(source, where + "[" + std::to_string(r) + "]", "must contain only numbers");
      const double x = v.get<double>();
      if (!std::isfinite(x)) bad(source, where + "[" + std::to_string(r) + "]", "contains a non-finite number");
      out.push_back(static_cast<T>(x));
    }
  }
}

}  // namespace

std::vector<const Demo*> Dataset::split(const std::string& name) const {
  std::vector<const Demo*> out;
  auto it = splits.find(name);
  if (it == splits.end()) return out;
  for (int id : it->second) out.push_back(&demos[static_cast<size_t>(id)]);
  return out;
}

std::string dataset_checksum(const json& j) { return hex64(fnv1a64(j.dump())); }

json dataset_to_json(const Dataset& d) {
  json j;
  j["format"] = kFormatName;
  j["format_version"] = Dataset::kFormatVersion;
  j["suite"] = d.suite;
  j["setting"] = d.setting;
  j["seed"] = d.seed;
  j["scale"] = d.scale;
  j["expert"] = d.expert;
  j["expert_version"] = d.expert_version;
  j["obs_dim"] = d.obs_dim;
  j["act_dim"] = d.act_dim;
  j["sim_dim"] = d.sim_dim;
  // Written only when present, so datasets without full states keep their bytes and checksums.
  if (d.full_state_dim > 0) j["full_state_dim"] = d.full_state_dim;
  j["generator"] = d.generator;
  j["worlds"] = d.worlds;
  json demos = json::array();
  for (const Demo& demo : d.demos) {
    json dj;
    dj["id"] = demo.id;
    dj["world"] = demo.variant.world;
    dj["params"] = demo.variant.params;
    dj["length"] = demo.length;
    dj["states"] = rows(demo.states, d.obs_dim);
    dj["actions"] = rows(demo.actions, d.act_dim);
    dj["sim_states"] = rows(demo.sim_states, d.sim_dim);
    if (d.full_state_dim > 0) dj["full_states"] = rows(demo.full_states, d.full_state_dim);
    demos.push_back(std::move(dj));
  }
  j["demos"] = std::move(demos);
  json splits = json::object();
  for (const auto& [name, ids] : d.splits) splits[name] = ids;
  j["splits"] = splits;
  j["checksum"] = dataset_checksum(j);
  return j;
}

Dataset dataset_from_json(const json& j, const std::string& source) {
  using vt = json::value_t;
  if (!j.is_object()) throw InputError("dataset '" + source + "': expected a JSON object at the top level");
  if (field(j, "format", vt::string, source, "").get<std::string>() != kFormatName)
    bad(source, "format", std::string("must be \"") + kFormatName + "\"");
  const int64_t version = field(j, "format_version", vt::number_integer, source, "").get<int64_t>();
  if (version != Dataset::kFormatVersion)
    bad(source, "format_version",
        "is " + std::to_string(version) + ", this build reads version " + std::to_string(Dataset::kFormatVersion));
  json body = j;
  const std::string stored = field(j, "checksum", vt::string, source, "").get<std::string>();
  body.erase("checksum");
  std::string actual;
  try {
    actual = dataset_checksum(body);
  } catch (const json::type_error& e) {  // a CBOR string that is not UTF-8 (CBOR's reader does not check)
    throw InputError("dataset '" + source + "' contains a string that is not valid UTF-8: " + e.what());
  }
  if (stored != actual)
    bad(source, "checksum",
        "does not match the content (stored " + stored + ", computed " + actual +
            "): the file was modified or corrupted");

  Dataset d;
  d.suite = field(j, "suite", vt::string, source, "").get<std::string>();
  d.setting = field(j, "setting", vt::string, source, "").get<std::string>();
  d.seed = field(j, "seed", vt::number_unsigned, source, "").get<uint64_t>();
  d.scale = field(j, "scale", vt::string, source, "").get<std::string>();
  d.expert = field(j, "expert", vt::string, source, "").get<std::string>();
  d.expert_version = field(j, "expert_version", vt::number_integer, source, "").get<int>();
  d.obs_dim = field(j, "obs_dim", vt::number_unsigned, source, "").get<size_t>();
  d.act_dim = field(j, "act_dim", vt::number_unsigned, source, "").get<size_t>();
  d.sim_dim = field(j, "sim_dim", vt::number_unsigned, source, "").get<size_t>();
  if (d.obs_dim == 0 || d.act_dim == 0) bad(source, "obs_dim/act_dim", "must be positive");
  if (j.contains("full_state_dim"))
    d.full_state_dim = field(j, "full_state_dim", vt::number_unsigned, source, "").get<size_t>();
  d.generator = field(j, "generator", vt::object, source, "");
  d.worlds = field(j, "worlds", vt::array, source, "");
  const json& demos = field(j, "demos", vt::array, source, "");
  d.demos.reserve(demos.size());
  for (size_t i = 0; i < demos.size(); ++i) {
    const std::string where = "demos[" + std::to_string(i) + "].";
    const json& dj = demos[i];
    Demo demo;
    if (field(dj, "id", vt::number_integer, source, where).get<int64_t>() != static_cast<int64_t>(i))
      bad(source, where + "id", "must equal its position " + std::to_string(i));
    demo.id = static_cast<int>(i);
    const int64_t world = field(dj, "world", vt::number_integer, source, where).get<int64_t>();
    demo.variant.world = world < 0 || world >= static_cast<int64_t>(d.worlds.size()) ? -1 : static_cast<int>(world);
    if (demo.variant.world < 0)
      bad(source, where + "world", "must index worlds (0.." + std::to_string(d.worlds.size()) + ")");
    for (const json& p : field(dj, "params", vt::array, source, where)) {
      if (!p.is_number()) bad(source, where + "params", "must contain only numbers");
      demo.variant.params.push_back(p.get<double>());
    }
    const int64_t length = field(dj, "length", vt::number_integer, source, where).get<int64_t>();
    if (length <= 0 || length > std::numeric_limits<int>::max())
      bad(source, where + "length", "must be a positive int");
    demo.length = static_cast<int>(length);
    const size_t T = static_cast<size_t>(demo.length);
    read_rows(field(dj, "states", vt::array, source, where), T, d.obs_dim, demo.states, source, where + "states");
    read_rows(field(dj, "actions", vt::array, source, where), T, d.act_dim, demo.actions, source, where + "actions");
    read_rows(field(dj, "sim_states", vt::array, source, where), T, d.sim_dim, demo.sim_states, source,
              where + "sim_states");
    if (d.full_state_dim > 0)
      read_rows(field(dj, "full_states", vt::array, source, where), T, d.full_state_dim, demo.full_states, source,
                where + "full_states");
    d.demos.push_back(std::move(demo));
  }
  const json& splits = field(j, "splits", vt::object, source, "");
  std::vector<std::string> owner(d.demos.size());  // the split holding each demo: splits must be disjoint
  for (const auto& [name, ids] : splits.items()) {
    bool known = false;
    for (const std::string& s : split_names()) known |= s == name;
    if (!known) bad(source, "splits." + name, "is not a split name; expected one of: " + join(split_names()));
    if (!ids.is_array()) bad(source, "splits." + name, "must be an array of demo ids");
    std::vector<int>& out = d.splits[name];
    for (const json& id : ids) {
      if (!id.is_number_integer() || id.get<long long>() < 0 ||
          id.get<long long>() >= static_cast<long long>(d.demos.size()))
        bad(source, "splits." + name, "contains an id outside 0.." + std::to_string(d.demos.size() - 1));
      const int demo = id.get<int>();
      std::string& holder = owner[static_cast<size_t>(demo)];
      if (!holder.empty())
        bad(source, "splits." + name,
            "shares demo " + std::to_string(demo) + " with split '" + holder +
                "': a demo belongs to one split, or a score on it would measure training or validation");
      holder = name;
      out.push_back(demo);
    }
  }
  if (!d.splits.count("seen")) bad(source, "splits.seen", "is missing");
  return d;
}

void save_dataset(const Dataset& d, const std::string& path) { write_json_file(path, dataset_to_json(d), -1); }

Dataset load_dataset(const std::string& path) { return dataset_from_json(read_json_file(path), path); }

}  // namespace osil
