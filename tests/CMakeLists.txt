# SPDX-License-Identifier: GPL-2.0-or-later
find_package(GTest REQUIRED)
# Debian's python3: the deck tests plot with its python3-matplotlib.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for the deck tests")
find_package(Python3 REQUIRED COMPONENTS Interpreter)
include(GoogleTest)

# --- unit tests of the plain-C++ physics (no LIGGGHTS), label `unit` --------
# soil_unit_test(<name> <library>...): unit/<name>.cpp linked with the libraries it tests.
function(soil_unit_test name)
  add_executable(${name} unit/${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  target_compile_features(${name} PRIVATE cxx_std_17)
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

# The parallel-bond kernel, split by what each file checks (shared fixture: unit/bond_test_support.h).
soil_unit_test(test_break_modes soil_bond_kernel)
soil_unit_test(test_bond_transport soil_bond_kernel)
soil_unit_test(test_strength_rules_timestep soil_bond_kernel)
soil_unit_test(test_uee soil_uee)
soil_unit_test(test_blade_geometry soil_blade_geometry)

# --- deck tests: real LIGGGHTS runs through the entry points ----------------
set(SOIL_DECK_ENVIRONMENT
  "SOIL_LAUNCHER=$<TARGET_FILE:liggghts-soil>"
  "SOIL_PRELOAD_LIBRARY=$<TARGET_FILE:liggghts_soil_preload>"
  "SOIL_STOCK_LIGGGHTS=/usr/bin/liggghts"
  "SOIL_BLADE=$<TARGET_FILE:soil-blade>"
  "SOIL_UEE=$<TARGET_FILE:soil-uee>"
  "PYTHONDONTWRITEBYTECODE=1")
if(TARGET liggghts-soil-overlay)
  list(APPEND SOIL_DECK_ENVIRONMENT "SOIL_OVERLAY=$<TARGET_FILE:liggghts-soil-overlay>")
endif()

# soil_deck_test(<name> <script> [args...])
function(soil_deck_test name script)
  add_test(NAME ${name}
           COMMAND ${Python3_EXECUTABLE} "${CMAKE_CURRENT_SOURCE_DIR}/${script}" ${ARGN})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${SOIL_DECK_ENVIRONMENT}" TIMEOUT 600
                       LABELS deck)
endfunction()

soil_deck_test(damping_local.falling_sphere_alpha_0.3 check_falling_sphere.py 0.3)
soil_deck_test(damping_local.falling_sphere_alpha_0.7 check_falling_sphere.py 0.7)
soil_deck_test(damping_local.clear_and_bad_input check_damping_input.py)

add_test(NAME abi_guard.rejects_mismatched_flags
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/check_abi_guard.sh" "${PROJECT_SOURCE_DIR}")
set_tests_properties(abi_guard.rejects_mismatched_flags PROPERTIES TIMEOUT 300)

include(parallel_bond_tests.cmake)
soil_deck_test(parallel_bond.bonded_block_mpi_and_restart check_bonded_block.py)
include(tillage_tests.cmake)
include(soil_strength_tests.cmake)
soil_deck_test(parallel_bond.bad_input check_bond_input.py)

add_test(NAME install.runs_from_prefix
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh" "${PROJECT_BINARY_DIR}")
include(calibration_tests.cmake)
include(effects_tests.cmake)
include(active_zone_tests.cmake)
include(hard_tests.cmake)
