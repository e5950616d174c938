// SPDX-License-Identifier: MIT
// Errors. InputError is anything the user can fix (a bad flag, file, name or value); the CLI prints its message
// on one line and exits with code 2. Anything else is a bug and exits with code 1.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace osil {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "a, b, c" for messages that list the known names.
std::string join(const std::vector<std::string>& names, const std::string& sep = ", ");

/// `value` as a finite number in [lo, hi]; otherwise InputError "<what>=<value> must be a number in [lo, hi]".
/// `what` names the option for the message (e.g. "setting 'x': option horizon", "ddt option lr").
double parse_number_in(const std::string& what, const std::string& value, double lo, double hi);
/// The same, and a whole number ("... must be an integer").
int64_t parse_integer_in(const std::string& what, const std::string& value, double lo, double hi);

/// A setting string split into its base and its ":key=value,key=value" overrides, in order. An override without
/// '=' is an InputError naming the setting and listing `known_keys` (for the message only; callers check keys).
struct SettingOverrides {
  std::string base;
  std::vector<std::pair<std::string, std::string>> items;
};
SettingOverrides split_setting(const std::string& setting, const std::string& known_keys);

}  // namespace osil
