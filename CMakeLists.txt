# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.22)
project(osil_bench VERSION 0.1.0 LANGUAGES CXX)

option(OSIL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(OSIL_BUILD_PERF "Build the Google Benchmark programs under benchmark/perf" ON)
# AddressSanitizer and UndefinedBehaviorSanitizer over the project's code (docs/reliability.md has the command).
option(OSIL_SANITIZE "Build with -fsanitize=address,undefined" OFF)
# libFuzzer targets (tests/fuzz/; clang only): the code instrumented for coverage, ASan and UBSan.
option(OSIL_FUZZ "Build the libFuzzer targets (CXX=clang++)" OFF)
# The Python module osil_bench (pybind11 and numpy from Debian; docs/python.md): built when pybind11 is found.
option(OSIL_BUILD_PYTHON "Build the Python module osil_bench" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(OSIL_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(OSIL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(box2d 2.4 REQUIRED)
find_package(fcl 0.7 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(Threads REQUIRED)
# LibTorch (Debian's CPU build, or a CUDA build given with CMAKE_PREFIX_PATH).
find_package(Torch REQUIRED)

# Build provenance recorded in every run file.
execute_process(COMMAND git rev-parse HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE OSIL_GIT_COMMIT_AT_CONFIGURE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)

# suites/core: the common task/demo/env API.
add_library(osil_core STATIC suites/core/io.cc suites/core/demo.cc suites/core/suite.cc)
target_include_directories(osil_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(osil_core PUBLIC nlohmann_json::nlohmann_json)

# suites/vpam. OBJECT libraries keep the static registrars that a static archive would let the linker drop.
add_library(osil_vpam OBJECT suites/vpam/maze.cc suites/vpam/world.cc suites/vpam/obstacles.cc
                             suites/vpam/expert.cc suites/vpam/vpam_env.cc suites/vpam/vpam_suite.cc)
target_link_libraries(osil_vpam PUBLIC osil_core box2d::box2d fcl)

# metrics: episode records -> scores, statistics, leaderboards.
# MuJoCo suites (Debian libmujoco-dev 2.2.2: headers in /usr/include/mujoco, no CMake package).
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
add_library(osil_mujoco OBJECT suites/mujoco/mj_model.cc suites/mujoco/mj_env.cc suites/mujoco/gym_tasks.cc
                               suites/mujoco/mw_tasks.cc suites/mujoco/manip_tasks.cc suites/mujoco/mj_tasks.cc
                               suites/mujoco/mj_suite.cc)
target_link_libraries(osil_mujoco PUBLIC osil_core ${MUJOCO_LIBRARY})
target_compile_definitions(osil_mujoco PRIVATE OSIL_MUJOCO_ASSETS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/suites/mujoco/assets")

add_library(osil_metrics STATIC metrics/stats.cc metrics/scores.cc metrics/leaderboard.cc metrics/compare.cc
            metrics/curves.cc metrics/schema.cc metrics/table.cc)
target_link_libraries(osil_metrics PUBLIC osil_core)

# benchmark: the learner API and registry, the protocol runner, rendering.
add_library(osil_runner STATIC benchmark/learner.cc benchmark/runner.cc benchmark/claim.cc benchmark/campaign.cc benchmark/provenance.cc
                               benchmark/render.cc benchmark/render_mujoco.cc benchmark/render_scene.cc
                               benchmark/render_curves.cc benchmark/report.cc benchmark/plugin.cc
                               benchmark/verify.cc)
# MuJoCo's offscreen view: EGL (Debian libegl-dev; Mesa's software rasteriser renders without a GPU or display).
find_library(EGL_LIBRARY EGL REQUIRED)
target_link_libraries(osil_runner PUBLIC osil_core osil_metrics osil_vpam osil_mujoco PkgConfig::CAIRO
                      ${EGL_LIBRARY} ${CMAKE_DL_LIBS})
target_compile_definitions(osil_runner PRIVATE OSIL_VERSION="${PROJECT_VERSION}"
                           OSIL_SOURCE_DIR="${CMAKE_SOURCE_DIR}" OSIL_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
# The commit and dirty state the binary is built from, refreshed at every build (provenance records it).
set(OSIL_BUILD_INFO_HEADER ${CMAKE_BINARY_DIR}/generated/osil_build_info.h)
add_custom_target(osil_build_info
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${OSIL_BUILD_INFO_HEADER} -P
                          ${CMAKE_SOURCE_DIR}/benchmark/cmake/build_info.cmake
                  BYPRODUCTS ${OSIL_BUILD_INFO_HEADER} COMMENT "Recording the source commit" VERBATIM)
add_dependencies(osil_runner osil_build_info)
target_include_directories(osil_runner PRIVATE ${CMAKE_BINARY_DIR}/generated)

# baselines: parameter-free imitators.
add_library(osil_baselines OBJECT baselines/replay/replay.cc baselines/match/match.cc)
target_link_libraries(osil_baselines PUBLIC osil_runner)

# ddt: the DDT learner (LibTorch).
# The trainer kit (networks, batches, imitators, curve, checkpoints, options) lives in ddt/ with DDT's trainer.
add_library(osil_ddt OBJECT ddt/osil_reward.cc ddt/networks.cc ddt/flat_parameters.cc ddt/fast_actor.cc ddt/imitator.cc ddt/curve.cc
                            ddt/options.cc ddt/q_probe.cc ddt/ddt_learner.cc)
target_link_libraries(osil_ddt PUBLIC osil_runner ${TORCH_LIBRARIES})
target_include_directories(osil_ddt PUBLIC /usr/include/eigen3)

# The paper's learned baselines, on the kit.
add_library(osil_learned_baselines OBJECT baselines/dcrl/dcrl.cc baselines/cbmrl/cbmrl.cc
                                          baselines/trans4osil/trans4osil.cc)
target_link_libraries(osil_learned_baselines PUBLIC osil_ddt)

set(OSIL_REGISTERED $<TARGET_OBJECTS:osil_vpam> $<TARGET_OBJECTS:osil_mujoco> $<TARGET_OBJECTS:osil_baselines>
                    $<TARGET_OBJECTS:osil_ddt> $<TARGET_OBJECTS:osil_learned_baselines>)

add_executable(osil-bench benchmark/cli/main.cc ${OSIL_REGISTERED})
target_link_libraries(osil-bench PRIVATE osil_runner ${TORCH_LIBRARIES} Threads::Threads)
# Plugins resolve the registry symbols from the executable.
set_target_properties(osil-bench PROPERTIES ENABLE_EXPORTS ON)

# Not in the sanitizer or fuzz builds: the interpreter would load the module without the sanitizers' runtime first.
if(OSIL_BUILD_PYTHON AND NOT OSIL_SANITIZE AND NOT OSIL_FUZZ)
  # Debian's interpreter (the one scripts/install-deps.sh gives numpy), not whatever python3 is first on PATH.
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND)
    # The suites and the parameter-free learners; Python learners join through osil_bench.evaluate.
    pybind11_add_module(osil_bench_python MODULE benchmark/python/osil_bench.cc $<TARGET_OBJECTS:osil_vpam>
                        $<TARGET_OBJECTS:osil_mujoco> $<TARGET_OBJECTS:osil_baselines>)
    set_target_properties(osil_bench_python PROPERTIES OUTPUT_NAME osil_bench
                                                       LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
    target_link_libraries(osil_bench_python PRIVATE osil_runner)
    # The interpreter the module is for, read by `./osil-bench python` and tests/install/check-install.sh.
    file(WRITE ${CMAKE_BINARY_DIR}/python/interpreter "${Python_EXECUTABLE}\n")
  else()
    message(STATUS "pybind11 not found: the Python module is not built (scripts/install-deps.sh installs it)")
  endif()
endif()

if(OSIL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB_RECURSE OSIL_TEST_SOURCES CONFIGURE_DEPENDS tests/*_test.cc)
  add_executable(osil_tests ${OSIL_TEST_SOURCES} tests/fuzz/targets.cc ${OSIL_REGISTERED})
  target_link_libraries(osil_tests PRIVATE osil_runner ${TORCH_LIBRARIES} GTest::gtest GTest::gtest_main
                        Threads::Threads)
  target_compile_definitions(osil_tests PRIVATE OSIL_TESTDATA_DIR="${CMAKE_SOURCE_DIR}/tests/testdata"
                             OSIL_CLI_PATH="$<TARGET_FILE:osil-bench>"
                             OSIL_TEST_PLUGIN_PATH="$<TARGET_FILE:osil_test_plugin>"
                             OSIL_TEST_KIT_PLUGIN_PATH="$<TARGET_FILE:osil_test_kit_plugin>"
                             OSIL_SOURCE_DIR_FOR_TESTS="${CMAKE_SOURCE_DIR}")
  add_dependencies(osil_tests osil-bench osil_test_plugin osil_test_kit_plugin)
  # A tiny learner built as a separate shared library, loaded with --plugin in a test.
  add_library(osil_test_plugin MODULE tests/benchmark/plugin/tiny_learner.cc)
  target_include_directories(osil_test_plugin PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(osil_test_plugin PRIVATE nlohmann_json::nlohmann_json)
  # A learner on the trainer kit as an outside researcher would build one: dcrl's file as a plugin; the kit's symbols
  # come from the executable.
  add_library(osil_test_kit_plugin MODULE baselines/dcrl/dcrl.cc)
  target_compile_definitions(osil_test_kit_plugin PRIVATE OSIL_AS_PLUGIN)
  target_include_directories(osil_test_kit_plugin PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(osil_test_kit_plugin PRIVATE ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json)
  if(TARGET osil_bench_python)
    add_test(NAME Python.Module COMMAND ${Python_EXECUTABLE} -m unittest -v tests/python/test_osil_bench.py
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(Python.Module PROPERTIES ENVIRONMENT
                         "PYTHONPATH=${CMAKE_BINARY_DIR}/python;OSIL_CLI=$<TARGET_FILE:osil-bench>;OMP_NUM_THREADS=1")
    add_dependencies(osil_tests osil_bench_python)
  endif()
  # The campaign scripts (scripts/*.py) on plans whose cells are in every state.
  if(Python_EXECUTABLE)
    add_test(NAME Scripts.CampaignStatus COMMAND ${Python_EXECUTABLE} -m unittest -v tests/scripts/test_campaign_status.py
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  endif()
  # The installed package from outside the tree (cmake --install, find_package, an outside plugin).
  add_test(NAME Install.AnOutsidePluginBuildsAgainstTheInstalledPackage
           COMMAND ${CMAKE_SOURCE_DIR}/tests/install/check-install.sh ${CMAKE_BINARY_DIR})
  include(GoogleTest)
  gtest_discover_tests(osil_tests DISCOVERY_TIMEOUT 60)
endif()

if(OSIL_BUILD_PERF)
  find_package(benchmark REQUIRED)
  add_executable(osil_perf benchmark/perf/vpam_perf.cc benchmark/perf/ddt_perf.cc benchmark/perf/baselines_perf.cc
                        benchmark/perf/mujoco_perf.cc benchmark/perf/soak_perf.cc
                        ${OSIL_REGISTERED})
  target_link_libraries(osil_perf PRIVATE osil_runner ${TORCH_LIBRARIES} benchmark::benchmark Threads::Threads)
endif()

if(OSIL_FUZZ)
  # The targets (tests/fuzz/targets.h), once, with the registered suites and learners; one libFuzzer binary each.
  add_library(osil_fuzz_targets OBJECT tests/fuzz/targets.cc)
  target_include_directories(osil_fuzz_targets PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(osil_fuzz_targets PUBLIC osil_ddt)
  foreach(target dataset run_file plan_file setting learner_options checkpoint)
    add_executable(fuzz_${target} tests/fuzz/fuzz_main.cc $<TARGET_OBJECTS:osil_fuzz_targets> ${OSIL_REGISTERED})
    target_compile_definitions(fuzz_${target} PRIVATE OSIL_FUZZ_TARGET=${target})
    target_link_libraries(fuzz_${target} PRIVATE osil_runner ${TORCH_LIBRARIES} Threads::Threads)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
  add_executable(fuzz_seeds tests/fuzz/fuzz_seeds.cc $<TARGET_OBJECTS:osil_fuzz_targets> ${OSIL_REGISTERED})
  target_link_libraries(fuzz_seeds PRIVATE osil_runner ${TORCH_LIBRARIES} Threads::Threads)
endif()

# The installed package (cmake --install build --prefix P): the executable, the data it reads (MuJoCo models, the
# run schema: found beside bin/ by data_path), the headers a plugin includes and osil_benchConfig.cmake, so that a
# plugin outside the tree builds with find_package(osil_bench) (docs/adding-a-learner.md).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(OSIL_INSTALL_INCLUDE_DIR ${CMAKE_INSTALL_INCLUDEDIR}/osil_bench)
set(OSIL_INSTALL_BIN_DIR ${CMAKE_INSTALL_BINDIR})
set(OSIL_INSTALL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/osil_bench)
install(TARGETS osil-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY suites/mujoco/assets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/osil_bench/mujoco-assets)
install(DIRECTORY docs/schema/ DESTINATION ${CMAKE_INSTALL_DATADIR}/osil_bench/schema)
foreach(dir benchmark suites ddt metrics baselines)
  install(DIRECTORY ${dir}/ DESTINATION ${OSIL_INSTALL_INCLUDE_DIR}/${dir} FILES_MATCHING PATTERN "*.h"
          PATTERN "perf" EXCLUDE PATTERN "cli" EXCLUDE)
endforeach()
configure_package_config_file(benchmark/cmake/osil_benchConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/osil_benchConfig.cmake INSTALL_DESTINATION ${OSIL_INSTALL_CMAKE_DIR}
                              PATH_VARS OSIL_INSTALL_INCLUDE_DIR OSIL_INSTALL_BIN_DIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/osil_benchConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/osil_benchConfig.cmake ${CMAKE_BINARY_DIR}/osil_benchConfigVersion.cmake
        DESTINATION ${OSIL_INSTALL_CMAKE_DIR})
# The Python module where the interpreter it was built for looks: Debian's python3 reads
# PREFIX/lib/python3.X/dist-packages for PREFIX=/usr/local (docs/python.md).
if(TARGET osil_bench_python)
  if(EXISTS /usr/lib/python3/dist-packages)
    set(osil_python_leaf dist-packages)
  else()
    set(osil_python_leaf site-packages)
  endif()
  set(OSIL_PYTHON_INSTALL_DIR lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/${osil_python_leaf}
      CACHE STRING "Where cmake --install puts the Python module osil_bench, relative to the prefix")
  install(TARGETS osil_bench_python LIBRARY DESTINATION ${OSIL_PYTHON_INSTALL_DIR} COMPONENT python)
endif()
