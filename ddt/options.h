// SPDX-License-Identifier: MIT
// The options of the learners built on the DDT trainer kit (ddt, dcrl, cbmrl, trans4osil), declared once: name,
// values, which learners take it, help, and how it sets the configuration. The parser, the error that lists the
// valid names, and `osil-bench list --options <learner>` all read this one table.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "benchmark/learner.h"

namespace osil::ddt {

struct DdtConfig;

/// The learners of the kit, one bit each: an option names the learners it applies to.
enum Method : unsigned { kDdt = 1, kDcrl = 2, kCbmrl = 4, kTrans4osil = 8 };
inline constexpr unsigned kSacMethods = kDdt | kDcrl | kCbmrl;  ///< The learners trained by SAC.
inline constexpr unsigned kAllMethods = kSacMethods | kTrans4osil;
const char* method_name(Method m);  ///< "ddt", "dcrl", "cbmrl", "trans4osil"

struct OptionDef {
  std::string name;
  std::string values;  ///< What it takes, in words: "integer in [1, 1e10]", "adam | rmsprop".
  unsigned methods;    ///< Method bits.
  std::string help;
  /// Parses `value` and sets the configuration; throws InputError naming the option and the valid values.
  std::function<void(DdtConfig&, const std::string& what, const std::string& value)> apply;
};

/// Every option of every kit learner, in the order `list --options` shows them.
const std::vector<OptionDef>& kit_options();

/// Applies one option for learner `method`: an unknown name, or one that does not apply to this learner, throws
/// InputError naming it and listing the learner's own options.
void apply_kit_option(DdtConfig& c, Method method, const std::string& key, const std::string& value);

/// The options of one learner, for `list --options`.
std::vector<LearnerOption> kit_option_list(Method method);

}  // namespace osil::ddt
