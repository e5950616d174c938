// SPDX-License-Identifier: MIT
// File input and output. Every write is atomic: the bytes go to a temporary file in the target's folder, are
// flushed, and the temporary is renamed over the target, so a crash never leaves a partial file.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace osil {

using json = nlohmann::json;

/// `<prefix>/share/osil_bench/<name>` when this code runs from an installed prefix (the program in `<prefix>/bin`,
/// or the Python module in `<prefix>/lib/python3.X/dist-packages`) and that path exists; otherwise `in_source` (the
/// source tree the binary was built from).
std::string data_path(const std::string& name, const std::string& in_source);

/// CBOR bytes as JSON, refusing (InputError) what nlohmann's reader would crash on: nesting deeper than 256 (its CBOR
/// reader recurses once per level: a small file of nested arrays overflows the stack) and text strings that are not
/// UTF-8 (which it accepts and its JSON writer then throws on). `what` names the input in messages.
json parse_cbor(const std::string& bytes, const std::string& what);
/// JSON text with the same depth limit (nlohmann's writer recurses once per level).
json parse_json_text(const std::string& bytes, const std::string& what);

/// Writes bytes atomically; creates missing parent folders. Throws InputError when the path is not writable.
void write_file_atomic(const std::string& path, const std::string& bytes);
/// Reads a whole file; throws InputError naming the path when it cannot be read.
std::string read_file(const std::string& path);
/// True when the path ends in ".cbor".
bool is_cbor_path(const std::string& path);
/// Serialises as CBOR when the path ends in ".cbor", else as indented JSON, and writes atomically.
void write_json_file(const std::string& path, const json& j, int indent = 1);
/// Parses JSON or CBOR (by extension); a parse error becomes an InputError naming the file and the position.
json read_json_file(const std::string& path);
/// j[key] when j is an object whose `key` holds a string, else `fallback`. For fields of outside files, where
/// json::value throws a type_error on a field of another type (or on a j that is not an object).
std::string string_field(const json& j, const std::string& key, const std::string& fallback = "");
/// Creates a folder and its parents; throws InputError on failure.
void make_dirs(const std::string& path);

}  // namespace osil
