# SPDX-License-Identifier: GPL-2.0-or-later
cmake_minimum_required(VERSION 3.18)
project(liggghts_soil VERSION 0.1.0 LANGUAGES C CXX)

include(GNUInstallDirs)
# The plain build needs no GoogleTest: the tests (tests/CMakeLists.txt) come with -DBUILD_TESTING=ON.
option(BUILD_TESTING "Build the unit and deck tests (needs GoogleTest)" OFF)
include(CTest)

# Without a build type the compiler would not optimise; the overlay LIGGGHTS takes the same flags.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Debug, Release, RelWithDebInfo or MinSizeRel" FORCE)
endif()

option(SOIL_TEST_OVERLAY "Also build the source-overlay LIGGGHTS and test it (minutes)" OFF)
set(LIGGGHTS_SOURCE_DIR "" CACHE PATH "LIGGGHTS-PUBLIC source tree for the overlay build")
set(SOIL_ABI_EXTRA_DEFINITIONS "" CACHE STRING
    "Extra preprocessor definitions for the ABI guard only (to test that it rejects a mismatch)")

set(SOIL_EXTENSION_DIR "${CMAKE_CURRENT_SOURCE_DIR}/src_extension")
set(SOIL_GENERATED_DIR "${CMAKE_CURRENT_BINARY_DIR}/generated")

# --- Debian's LIGGGHTS and Open MPI -----------------------------------------
find_path(LIGGGHTS_INCLUDE_DIR lammps.h PATH_SUFFIXES liggghts
          DOC "LIGGGHTS headers (Debian: libliggghts-dev)")
find_library(LIGGGHTS_LIBRARY liggghts DOC "libliggghts.so (Debian: libliggghts-dev)")
if(NOT LIGGGHTS_INCLUDE_DIR OR NOT LIGGGHTS_LIBRARY)
  message(FATAL_ERROR "LIGGGHTS headers or library not found: install libliggghts-dev")
endif()
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI REQUIRED COMPONENTS C CXX)

# Debian built libliggghts with these; headers must see the same (they change class layouts, not
# includes: no VTK or JPEG header is needed, fix parallel_bond/vtk writes its XML itself).
set(SOIL_LIGGGHTS_DEFINITIONS LAMMPS_VTK LAMMPS_JPEG OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)

include("${SOIL_EXTENSION_DIR}/plugin/SoilStyleHeaders.cmake")
soil_generate_liggghts_style_headers("${LIGGGHTS_INCLUDE_DIR}" "${SOIL_GENERATED_DIR}")
soil_generate_extension_style_headers("${SOIL_EXTENSION_DIR}"
  "${SOIL_EXTENSION_DIR}/style_contact_model_user.whitelist" "${SOIL_GENERATED_DIR}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  "${SOIL_EXTENSION_DIR}/style_contact_model_user.whitelist")

# --- ABI guard: our view of the classes must match the library's ------------
set(abi_definitions "")
foreach(definition IN LISTS SOIL_LIGGGHTS_DEFINITIONS SOIL_ABI_EXTRA_DEFINITIONS)
  list(APPEND abi_definitions "-D${definition}")
endforeach()
try_run(SOIL_ABI_RUN SOIL_ABI_COMPILED "${CMAKE_CURRENT_BINARY_DIR}/abi_probe"
  "${SOIL_EXTENSION_DIR}/plugin/abi_probe.cpp"
  CMAKE_FLAGS "-DINCLUDE_DIRECTORIES=${SOIL_GENERATED_DIR};${LIGGGHTS_INCLUDE_DIR}"
  COMPILE_DEFINITIONS ${abi_definitions}
  LINK_LIBRARIES "${LIGGGHTS_LIBRARY}" MPI::MPI_CXX
  COMPILE_OUTPUT_VARIABLE abi_compile_output
  RUN_OUTPUT_VARIABLE abi_run_output)
if(NOT SOIL_ABI_COMPILED)
  message(FATAL_ERROR "ABI guard: the probe did not compile against ${LIGGGHTS_INCLUDE_DIR}:\n"
                      "${abi_compile_output}")
endif()
if(NOT SOIL_ABI_RUN EQUAL 0)
  string(JOIN " " abi_flags ${abi_definitions})
  message(FATAL_ERROR "ABI guard: ${LIGGGHTS_LIBRARY} was built with other preprocessor flags "
    "than this build uses (${abi_flags}); class layouts differ and the plugin would crash "
    "at run time. Sizes compared:\n${abi_run_output}")
endif()
message(STATUS "ABI guard: class layouts of ${LIGGGHTS_LIBRARY} match")
unset(SOIL_ABI_RUN CACHE)

# --- the bond physics kernel: plain C++ headers, no LIGGGHTS ----------------
# The bond batch runs in SIMD lanes (parallel_bond_batch.h, BondBatch): square roots vectorise
# only without errno, and no multiply-add may be fused, so that the AVX-512, AVX2 and SSE2 variants
# and the one-bond path give the same bits. g++'s pairwise (SLP) vectoriser packs the kernel's
# 3-vectors into shuffles that cost more than they save (soil-kernel-benchmark); bits unchanged.
add_library(soil_bond_kernel INTERFACE)
target_include_directories(soil_bond_kernel INTERFACE "${SOIL_EXTENSION_DIR}")
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(SOIL_KERNEL_COMPILE_OPTIONS -fno-math-errno -ffp-contract=off)
endif()
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND SOIL_KERNEL_COMPILE_OPTIONS -fno-tree-slp-vectorize)
endif()
target_compile_options(soil_bond_kernel INTERFACE ${SOIL_KERNEL_COMPILE_OPTIONS})

# --- the plugin: our styles as a library over Debian's libliggghts ----------
file(GLOB SOIL_STYLE_SOURCES CONFIGURE_DEPENDS "${SOIL_EXTENSION_DIR}/*.cpp")
add_library(liggghts_soil SHARED ${SOIL_STYLE_SOURCES}
            "${SOIL_EXTENSION_DIR}/plugin/soil_style_registry.cpp")
target_include_directories(liggghts_soil PUBLIC
  "${SOIL_EXTENSION_DIR}" "${SOIL_EXTENSION_DIR}/plugin" "${SOIL_GENERATED_DIR}")
# SYSTEM: the installed headers' own warnings are not ours to fix.
target_include_directories(liggghts_soil SYSTEM PUBLIC "${LIGGGHTS_INCLUDE_DIR}")
target_compile_definitions(liggghts_soil PUBLIC ${SOIL_LIGGGHTS_DEFINITIONS})
target_link_libraries(liggghts_soil PUBLIC "${LIGGGHTS_LIBRARY}" MPI::MPI_CXX ${CMAKE_DL_LIBS})
# The library exports ~15k symbols, template instances among them; ours must
# not interpose them. C++11 because the same sources build inside LIGGGHTS.
set(SOIL_PLUGIN_COMPILE_OPTIONS -fvisibility=hidden -fvisibility-inlines-hidden -Wall)
target_compile_options(liggghts_soil PRIVATE ${SOIL_PLUGIN_COMPILE_OPTIONS})
target_link_libraries(liggghts_soil PRIVATE soil_bond_kernel)
set_target_properties(liggghts_soil PROPERTIES CXX_STANDARD 11 CXX_STANDARD_REQUIRED ON
  INSTALL_RPATH "$ORIGIN")

add_executable(liggghts-soil "${SOIL_EXTENSION_DIR}/plugin/soil_launcher_main.cpp"
                             "${SOIL_EXTENSION_DIR}/plugin/post_create_hook.cpp")
target_link_libraries(liggghts-soil PRIVATE liggghts_soil)
target_compile_options(liggghts-soil PRIVATE ${SOIL_PLUGIN_COMPILE_OPTIONS})
file(RELATIVE_PATH SOIL_BIN_TO_LIB "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_LIBDIR}")
set_target_properties(liggghts-soil PROPERTIES ENABLE_EXPORTS ON CXX_STANDARD 11
  INSTALL_RPATH "$ORIGIN/${SOIL_BIN_TO_LIB}")

add_library(liggghts_soil_preload SHARED "${SOIL_EXTENSION_DIR}/plugin/post_create_hook.cpp")
target_link_libraries(liggghts_soil_preload PRIVATE liggghts_soil)
target_compile_options(liggghts_soil_preload PRIVATE ${SOIL_PLUGIN_COMPILE_OPTIONS})
set_target_properties(liggghts_soil_preload PROPERTIES CXX_STANDARD 11 INSTALL_RPATH "$ORIGIN")

install(TARGETS liggghts_soil liggghts_soil_preload LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS liggghts-soil RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/liggghts-soil/examples)

# The bond kernel alone, for its cost (tests/README.md, "Benchmarks"): not a test.
add_executable(soil-kernel-benchmark tests/benchmarks/kernel_benchmark.cpp)
target_link_libraries(soil-kernel-benchmark PRIVATE soil_bond_kernel)
set_target_properties(soil-kernel-benchmark PROPERTIES CXX_STANDARD 11 CXX_STANDARD_REQUIRED ON)

# --- tools, calibration, the source overlay ---------------------------------
add_subdirectory(src_extension/tools)
add_subdirectory(calibration)

if(LIGGGHTS_SOURCE_DIR)
  include("${SOIL_EXTENSION_DIR}/cmake/LiggghtsOverlay.cmake")
endif()

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
