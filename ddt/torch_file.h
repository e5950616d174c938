// SPDX-License-Identifier: MIT
// Saving LibTorch values (modules, optimisers, tensors) to files through memory: LibTorch's own file writer aborts the
// process when a write fails (a full disk: its destructor throws during the unwinding), so the bytes are serialised
// in memory and written with write_file_atomic, whose failure is an InputError naming the file.
#pragma once

#include <torch/torch.h>

#include <sstream>
#include <string>

#include "suites/core/io.h"

namespace osil::ddt {

template <class Value>
void save_torch_file(const Value& value, const std::string& path) {
  std::ostringstream bytes;
  torch::save(value, bytes);
  write_file_atomic(path, bytes.str());
}

}  // namespace osil::ddt
