# SPDX-License-Identifier: MIT
# A learner plugin built outside the source tree against the installed package, as a researcher builds one
# (tests/install/check-install.sh drives it). LEARNER_SOURCE: the learner's file (the tests' tiny learner).
cmake_minimum_required(VERSION 3.22)
project(outside_plugin CXX)
find_package(osil_bench 0.1 REQUIRED)
osil_bench_add_plugin(outside_learner ${LEARNER_SOURCE})
