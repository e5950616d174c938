// SPDX-License-Identifier: MIT
// Errors. InputError is anything the user can fix (a bad flag, file, name or value); the CLI prints its message
// on one line and exits with code 2. Anything else is a bug and exits with code 1.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace osil {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "a, b, c" for messages that list the known names.
std::string join(const std::vector<std::string>& names, const std::string& sep = ", ");

}  // namespace osil
