// SPDX-License-Identifier: MIT
#include "suites/core/io.h"

#include <dlfcn.h>
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "suites/core/error.h"

namespace osil {

double parse_number_in(const std::string& what, const std::string& value, double lo, double hi) {
  size_t used = 0;
  double x = 0;
  try {
    x = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != value.size() || !std::isfinite(x) || x < lo || x > hi) {
    std::ostringstream msg;
    msg << what << "=" << value << " must be a number in [" << lo << ", " << hi << "]";
    throw InputError(msg.str());
  }
  return x;
}

int64_t parse_integer_in(const std::string& what, const std::string& value, double lo, double hi) {
  const double x = parse_number_in(what, value, lo, hi);
  if (x != std::floor(x)) throw InputError(what + "=" + value + " must be an integer");
  return static_cast<int64_t>(x);
}

SettingOverrides split_setting(const std::string& setting, const std::string& known_keys) {
  SettingOverrides out;
  const size_t colon = setting.find(':');
  out.base = setting.substr(0, colon);
  if (colon == std::string::npos) return out;
  std::stringstream opts(setting.substr(colon + 1));
  std::string item;
  while (std::getline(opts, item, ',')) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos)
      throw InputError("setting '" + setting + "': override '" + item + "' must be key=value; keys: " + known_keys);
    out.items.emplace_back(item.substr(0, eq), item.substr(eq + 1));
  }
  return out;
}

std::string join(const std::vector<std::string>& names, const std::string& sep) {
  std::string out;
  for (size_t i = 0; i < names.size(); ++i) out += (i ? sep : "") + names[i];
  return out;
}

void make_dirs(const std::string& path) {
  if (path.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) throw InputError("cannot create folder '" + path + "': " + ec.message());
}

namespace {

// nlohmann's DOM builder behind a depth limit: the reader stops at the first container past it, before recursing.
class DepthLimitedSax : public nlohmann::detail::json_sax_dom_parser<json> {
 public:
  using Base = nlohmann::detail::json_sax_dom_parser<json>;
  static constexpr int kMaxDepth = 256;
  explicit DepthLimitedSax(json& root) : Base(root, true) {}
  bool start_object(std::size_t n) { return ++depth_ <= kMaxDepth && Base::start_object(n); }
  bool end_object() { return --depth_, Base::end_object(); }
  bool start_array(std::size_t n) { return ++depth_ <= kMaxDepth && Base::start_array(n); }
  bool end_array() { return --depth_, Base::end_array(); }
  bool too_deep() const { return depth_ > kMaxDepth; }

 private:
  int depth_ = 0;
};

}  // namespace

namespace {

json parse_limited(const std::string& bytes, const std::string& what, json::input_format_t format) {
  json j;
  DepthLimitedSax sax(j);
  const bool ok = json::sax_parse(bytes, &sax, format);
  if (sax.too_deep())
    throw InputError(what + " nests deeper than " + std::to_string(DepthLimitedSax::kMaxDepth) + " levels");
  if (!ok) throw InputError(what + " is not valid " + (format == json::input_format_t::cbor ? "CBOR" : "JSON"));
  return j;
}

}  // namespace

json parse_json_text(const std::string& bytes, const std::string& what) {
  return parse_limited(bytes, what, json::input_format_t::json);
}

namespace {

bool valid_utf8(const std::string& s) {
  size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    const size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (n == 0 || i + n > s.size()) return false;
    for (size_t k = 1; k < n; ++k)
      if ((static_cast<unsigned char>(s[i + k]) >> 6) != 0x2) return false;
    i += n;
  }
  return true;
}

// Every string and key of `j` is UTF-8 (depth is bounded by the reader's limit).
bool strings_are_utf8(const json& j) {
  if (j.is_string()) return valid_utf8(j.get_ref<const std::string&>());
  if (j.is_object()) {
    for (const auto& [key, value] : j.items())
      if (!valid_utf8(key) || !strings_are_utf8(value)) return false;
  } else if (j.is_array()) {
    for (const json& v : j)
      if (!strings_are_utf8(v)) return false;
  }
  return true;
}

}  // namespace

namespace {

// One walk over a CBOR item's headers (RFC 8949), iterative, before nlohmann's reader sees it. That reader recurses
// once per chunk of an indefinite-length string without calling the SAX handler, so a run of 0x5f bytes overflowed
// the stack whatever DepthLimitedSax allows. Here a chunk must be a definite-length string of the string's own
// major type (as RFC 8949 3.2.3 requires), containers nest at most kMaxDepth deep, and every length fits the file.
// Returns what is wrong, or "" when the structure is sound (values are left to the reader).
std::string cbor_structure_problem(const std::string& bytes) {
  struct Open {
    int major;  // 2, 3 (indefinite string), 4 (array), 5 (map)
    bool indefinite;
    uint64_t remaining;  // items still to come, for definite containers
  };
  std::vector<Open> open;
  size_t at = 0;
  const size_t n = bytes.size();
  const auto byte = [&](size_t i) { return static_cast<uint8_t>(bytes[i]); };
  while (true) {
    if (at >= n) return "it ends inside an item";
    const uint8_t initial = byte(at++);
    const int major = initial >> 5, info = initial & 31;
    uint64_t arg = static_cast<uint64_t>(info);
    if (info == 31) {
      if (major == 7) {  // "break": closes the innermost indefinite item
        if (open.empty() || !open.back().indefinite) return "a break code outside an indefinite-length item";
        open.pop_back();
      } else if (major < 2 || major == 6) {
        return "an indefinite length on an integer or tag";
      } else if (!open.empty() && open.back().indefinite && open.back().major <= 3) {
        return "an indefinite-length chunk inside an indefinite-length string";
      } else {
        if (open.size() >= static_cast<size_t>(DepthLimitedSax::kMaxDepth))
          return "it nests deeper than " + std::to_string(DepthLimitedSax::kMaxDepth) + " levels";
        open.push_back({major, true, 0});
        continue;  // the item is complete at its break
      }
    } else {
      if (info >= 28) return "a reserved length code";
      if (info >= 24) {
        const size_t width = size_t{1} << (info - 24);
        if (n - at < width) return "it ends inside a length";
        arg = 0;
        for (size_t k = 0; k < width; ++k) arg = arg << 8 | byte(at + k);
        at += width;
      }
      if (!open.empty() && open.back().indefinite && open.back().major <= 3 && major != open.back().major)
        return "a chunk of another type inside an indefinite-length string";
      if (major == 2 || major == 3) {
        if (arg > n - at) return "a string longer than the file";
        at += static_cast<size_t>(arg);
      } else if (major == 4 || major == 5) {
        if (arg > n - at) return "a container with more items than the file has bytes";
        if (arg > 0) {
          if (open.size() >= static_cast<size_t>(DepthLimitedSax::kMaxDepth))
            return "it nests deeper than " + std::to_string(DepthLimitedSax::kMaxDepth) + " levels";
          open.push_back({major, false, major == 5 ? 2 * arg : arg});
          continue;
        }
      } else if (major == 6) {
        continue;  // a tag prefixes the next item, which completes it
      }
    }
    // An item is complete: count it against the definite containers it closes.
    while (!open.empty() && !open.back().indefinite && --open.back().remaining == 0) open.pop_back();
    if (open.empty()) return "";
  }
}

}  // namespace

json parse_cbor(const std::string& bytes, const std::string& what) {
  const std::string problem = cbor_structure_problem(bytes);
  if (!problem.empty()) throw InputError(what + " is not valid CBOR (" + problem + ")");
  json j = parse_limited(bytes, what, json::input_format_t::cbor);
  // CBOR's reader does not check that text is UTF-8; JSON output (and every checksum) needs it to be.
  if (!strings_are_utf8(j)) throw InputError(what + " contains a string that is not valid UTF-8");
  return j;
}

std::string data_path(const std::string& name, const std::string& in_source) {
  namespace fs = std::filesystem;
  std::error_code ec;
  // PREFIX/share/osil_bench/NAME of an installed copy, found from the installed file that holds this code: the
  // executable (PREFIX/bin/osil-bench) or the Python module (PREFIX/lib/python3.X/dist-packages/osil_bench*.so,
  // loaded by an interpreter that lives elsewhere).
  std::vector<fs::path> holders;
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&data_path), &info) != 0 && info.dli_fname && *info.dli_fname)
    holders.emplace_back(fs::weakly_canonical(info.dli_fname, ec));
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) holders.push_back(exe);
  for (const fs::path& holder : holders) {
    const fs::path dir = holder.parent_path();
    const std::string leaf = dir.filename().string();
    fs::path prefix;
    if (leaf == "bin")
      prefix = dir.parent_path();
    else if (leaf == "dist-packages" || leaf == "site-packages")
      prefix = dir.parent_path().parent_path().parent_path();
    else
      continue;
    const fs::path installed = prefix / "share" / "osil_bench" / name;
    if (fs::exists(installed, ec)) return installed.string();
  }
  return in_source;
}

void write_file_atomic(const std::string& path, const std::string& bytes) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  if (target.has_parent_path()) make_dirs(target.parent_path().string());
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw InputError("cannot write '" + path + "': " + std::strerror(errno));
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      throw InputError("cannot write '" + path + "': " + why);
    }
    done += static_cast<size_t>(n);
  }
  ::fsync(fd);
  ::close(fd);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw InputError("cannot write '" + path + "': " + why);
  }
}

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError("'" + path + "' is a folder, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read '" + path + "': " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool is_cbor_path(const std::string& path) {
  return path.size() >= 5 && path.compare(path.size() - 5, 5, ".cbor") == 0;
}

void write_json_file(const std::string& path, const json& j, int indent) {
  if (is_cbor_path(path)) {
    const std::vector<uint8_t> bytes = json::to_cbor(j);
    write_file_atomic(path, std::string(bytes.begin(), bytes.end()));
  } else {
    write_file_atomic(path, j.dump(indent) + "\n");
  }
}

std::string string_field(const json& j, const std::string& key, const std::string& fallback) {
  if (!j.is_object()) return fallback;
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : fallback;
}

json read_json_file(const std::string& path) {
  const std::string bytes = read_file(path);
  if (bytes.empty()) throw InputError("'" + path + "' is empty");
  try {
    if (is_cbor_path(path)) return parse_cbor(bytes, "'" + path + "'");
    return parse_json_text(bytes, "'" + path + "'");
  } catch (const json::exception& e) {
    throw InputError("'" + path + "' is not valid " + std::string(is_cbor_path(path) ? "CBOR" : "JSON") +
                     " (truncated or corrupt?): " + e.what());
  }
}

}  // namespace osil
