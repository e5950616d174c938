// SPDX-License-Identifier: MIT
// MuJoCo models of the MuJoCo suites: loaded once per task and shared read-only by every env of that task (one
// mjData per env, MuJoCo's own testspeed pattern). The MJCF files live in suites/mujoco/assets/, written by this
// project from the task descriptions in docs/suites/mujoco.md.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>

namespace osil::mujoco {

using ModelPtr = std::shared_ptr<const mjModel>;

/// The folder of the bundled MJCF files (set at build time; OSIL_MUJOCO_ASSETS in the environment overrides it).
std::string assets_dir();

/// Loads an MJCF file; throws InputError naming the file and MuJoCo's own message when it is missing or invalid.
/// The first load routes MuJoCo's warnings to stderr (not MUJOCO_LOG.TXT in the working folder).
ModelPtr load_model_file(const std::string& path);

/// A bundled model by name ("reacher" -> assets_dir()/reacher.xml), cached: every call returns the same model.
ModelPtr bundled_model(const std::string& name);

/// The id of a named object; throws InputError naming the model and the missing object (a model file edited out of
/// step with its task).
int object_id(const mjModel& model, mjtObj type, const char* name);

/// mjData for a model, freed with it.
std::unique_ptr<mjData, void (*)(mjData*)> make_data(const mjModel& model);

}  // namespace osil::mujoco
