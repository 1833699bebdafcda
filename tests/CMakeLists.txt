# SPDX-License-Identifier: GPL-2.0-or-later
# The test suite, configured only with -DBUILD_TESTING=ON. Each group of tests (the part of a
# test's name before the first dot) is defined in one tests/*_tests.cmake file, included below.
find_package(GTest REQUIRED)
include(GoogleTest)

# The deck tests need a Python with matplotlib, numpy and VTK's modules: -DPython3_EXECUTABLE=...,
# else the first python3 on PATH that has them (a virtualenv's or pyenv's often lacks them).
set(soil_python_modules "import matplotlib, numpy, vtkmodules")
if(NOT Python3_EXECUTABLE)
  string(REPLACE ":" ";" path_dirs "$ENV{PATH}")
  foreach(dir IN LISTS path_dirs)
    if(EXISTS "${dir}/python3")
      execute_process(COMMAND "${dir}/python3" -c "${soil_python_modules}"
                      RESULT_VARIABLE modules_missing OUTPUT_QUIET ERROR_QUIET)
      if(NOT modules_missing)
        set(Python3_EXECUTABLE "${dir}/python3" CACHE FILEPATH "Python of the deck tests")
        break()
      endif()
    endif()
  endforeach()
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)
execute_process(COMMAND "${Python3_EXECUTABLE}" -c "${soil_python_modules}"
                RESULT_VARIABLE modules_missing OUTPUT_QUIET ERROR_QUIET)
if(modules_missing)
  message(FATAL_ERROR "${Python3_EXECUTABLE} cannot import matplotlib, numpy and vtkmodules, which "
    "the deck tests need: install python3-matplotlib and python3-vtk9 (Debian), or configure with "
    "-DPython3_EXECUTABLE=<a python3 that has them>.")
endif()
# Debian's LIGGGHTS executable: the deck tests' LD_PRELOAD entry point.
find_program(LIGGGHTS_EXECUTABLE liggghts REQUIRED DOC "Debian's liggghts (package liggghts)")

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
soil_unit_test(test_strength_scatter soil_bond_kernel)
soil_unit_test(test_bond_batch soil_bond_kernel)
soil_unit_test(test_uee soil_uee)
soil_unit_test(test_blade_geometry soil_blade_geometry)
soil_unit_test(test_tool_geometry soil_tool_geometry)

# --- deck tests: real LIGGGHTS runs through the entry points, label `deck` --
set(SOIL_DECK_ENVIRONMENT
  "SOIL_LAUNCHER=$<TARGET_FILE:liggghts-soil>"
  "SOIL_PRELOAD_LIBRARY=$<TARGET_FILE:liggghts_soil_preload>"
  "SOIL_STOCK_LIGGGHTS=${LIGGGHTS_EXECUTABLE}"
  "SOIL_BLADE=$<TARGET_FILE:soil-blade>"
  "SOIL_TOOL=$<TARGET_FILE:soil-tool>"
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

include(damping_tests.cmake)
include(build_tests.cmake)
include(parallel_bond_tests.cmake)
include(tillage_tests.cmake)
include(soil_strength_tests.cmake)
include(strength_scatter_tests.cmake)
include(calibration_tests.cmake)
include(rolling_tests.cmake)
include(active_zone_tests.cmake)
include(hard_tests.cmake)
include(accuracy_tests.cmake)
