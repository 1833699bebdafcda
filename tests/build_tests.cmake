# SPDX-License-Identifier: GPL-2.0-or-later
# Tests of the build itself (label `build`): the plain configure needs no GoogleTest, the ABI
# guard refuses mismatched layouts to the byte, and `cmake --install` gives a launcher and
# preload library that run from the prefix.
add_test(NAME build.plain_configure_without_gtest
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/check_plain_configure.sh" "${PROJECT_SOURCE_DIR}")
set_tests_properties(build.plain_configure_without_gtest PROPERTIES TIMEOUT 300 LABELS build)

add_test(NAME abi_guard.rejects_mismatched_flags
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/check_abi_guard.sh" "${PROJECT_SOURCE_DIR}")
set_tests_properties(abi_guard.rejects_mismatched_flags PROPERTIES TIMEOUT 300 LABELS build)

add_test(NAME install.runs_from_prefix
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh" "${PROJECT_BINARY_DIR}"
                 "${CMAKE_INSTALL_BINDIR}" "${CMAKE_INSTALL_LIBDIR}" "${CMAKE_INSTALL_DATADIR}"
                 "${LIGGGHTS_EXECUTABLE}")
set_tests_properties(install.runs_from_prefix PROPERTIES TIMEOUT 300 LABELS build)

# Jobs side by side through the drivers' mpirun prefix are not bound to the same cores.
add_test(NAME drivers.jobs_side_by_side_unbound
         COMMAND ${Python3_EXECUTABLE} "${CMAKE_CURRENT_SOURCE_DIR}/check_jobs_side_by_side.py")
set_tests_properties(drivers.jobs_side_by_side_unbound PROPERTIES TIMEOUT 300 LABELS build)
