# SPDX-License-Identifier: GPL-2.0-or-later
#
# Source overlay: builds `liggghts-soil-overlay`, a complete LIGGGHTS
# executable made from the LIGGGHTS-PUBLIC tree at LIGGGHTS_SOURCE_DIR with the
# top-level *.h/*.cpp of SOIL_EXTENSION_DIR compiled in, exactly as if they had
# been dropped into its src/. The user's tree is only read: src/ is copied into
# the build tree, fixed there for g++ 12, and our files go on top.
# See README.md beside this file.

if(NOT DEFINED SOIL_EXTENSION_DIR)
  set(SOIL_EXTENSION_DIR "${CMAKE_SOURCE_DIR}/src_extension" CACHE PATH
      "Folder whose top-level *.h and *.cpp files are compiled into liggghts-soil-overlay")
endif()

set(_soil_stock_dir "${LIGGGHTS_SOURCE_DIR}/src")
if(NOT EXISTS "${_soil_stock_dir}/Make.sh" OR NOT EXISTS "${_soil_stock_dir}/lammps.cpp")
  message(FATAL_ERROR "LIGGGHTS_SOURCE_DIR='${LIGGGHTS_SOURCE_DIR}' is not a LIGGGHTS-PUBLIC "
                      "tree: src/Make.sh and src/lammps.cpp are missing.")
endif()

include(GNUInstallDirs)
include("${CMAKE_CURRENT_LIST_DIR}/../plugin/SoilStyleHeaders.cmake") # soil_write_if_changed

set(_soil_overlay_dir "${CMAKE_BINARY_DIR}/liggghts-overlay/src")
file(MAKE_DIRECTORY "${_soil_overlay_dir}")

# The two g++ 12 errors in LIGGGHTS-PUBLIC 3.8.0; a tree that already has the
# fix passes, any other tree stops here rather than with a compiler error.
function(_soil_overlay_copy_fixed source old new)
  get_filename_component(name "${source}" NAME)
  file(READ "${source}" text)
  string(FIND "${text}" "${old}" at)
  if(at EQUAL -1)
    string(FIND "${text}" "${new}" already)
    if(already EQUAL -1)
      message(FATAL_ERROR "${source} contains neither '${old}' nor '${new}': this is not the "
                          "LIGGGHTS-PUBLIC 3.8.0 code the g++ 12 fix in LiggghtsOverlay.cmake is for.")
    endif()
  endif()
  string(REPLACE "${old}" "${new}" text "${text}")
  soil_write_if_changed("${_soil_overlay_dir}/${name}" "${text}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${source}")
endfunction()

# "<ENUM>" names and Make.sh's weights (id + 1) of one kind of contact model,
# in the order of Make.sh's grep over <kind>_model_*.h.
function(_soil_overlay_models kind)
  string(TOUPPER "${kind}" upper)
  set(names "")
  set(weights "")
  set(ids "")
  # Make.sh adds OFF in front of these three kinds; normal and surface have none.
  if(kind MATCHES "^(tangential|cohesion|rolling)$")
    set(names "${upper}_OFF")
    set(weights 1)
  endif()
  file(GLOB headers "${_soil_overlay_dir}/${kind}_model_*.h")
  foreach(header IN LISTS headers)
    file(STRINGS "${header}" declarations REGEX "^${upper}_MODEL\\(")
    foreach(declaration IN LISTS declarations)
      if(NOT declaration MATCHES "^${upper}_MODEL\\((.+),[ \t]*(.+),[ \t]*(.+)\\)")
        continue()
      endif()
      string(STRIP "${CMAKE_MATCH_3}" id)
      if(id IN_LIST ids)
        message(FATAL_ERROR "Duplicate ${kind} model identifier ${id} (${header}): "
                            "every ${upper}_MODEL needs its own number.")
      endif()
      list(APPEND ids "${id}")
      list(APPEND names "${CMAKE_MATCH_1}")
      math(EXPR weight "${id} + 1")
      list(APPEND weights "${weight}")
    endforeach()
  endforeach()
  set(${kind}_names "${names}" PARENT_SCOPE)
  set(${kind}_weights "${weights}" PARENT_SCOPE)
endfunction()

# style_contact_model.h by the rule of `Make.sh models` (which takes about a
# minute in sh): LIGGGHTS' cached style_contact_model.whitelist if the tree has
# one, else every combination when there are at most 1200, else those with
# tangential on and a weight product below 30; then the lines of the whitelist
# files not yet present. Only these combinations get compiled templates.
function(_soil_overlay_contact_models whitelists)
  foreach(kind surface normal tangential cohesion rolling)
    _soil_overlay_models(${kind})
  endforeach()

  set(lines "")
  if(EXISTS "${_soil_stock_dir}/style_contact_model.whitelist")
    file(STRINGS "${_soil_stock_dir}/style_contact_model.whitelist" lines)
  else()
    set(combinations 1)
    foreach(kind surface normal tangential cohesion rolling)
      list(LENGTH ${kind}_names n)
      math(EXPR combinations "${combinations} * ${n}")
    endforeach()
    foreach(s IN ZIP_LISTS surface_names surface_weights)
      foreach(n IN ZIP_LISTS normal_names normal_weights)
        math(EXPR sn "${s_1} * ${n_1}")
        foreach(t IN ZIP_LISTS tangential_names tangential_weights)
          math(EXPR snt "${sn} * ${t_1}")
          foreach(c IN ZIP_LISTS cohesion_names cohesion_weights)
            math(EXPR sntc "${snt} * ${c_1}")
            foreach(r IN ZIP_LISTS rolling_names rolling_weights)
              math(EXPR product "${sntc} * ${r_1}")
              if((product LESS 30 AND t_1 GREATER 1) OR combinations LESS_EQUAL 1200)
                list(APPEND lines "GRAN_MODEL(${n_0}, ${t_0}, ${c_0}, ${r_0}, ${s_0})")
              endif()
            endforeach()
          endforeach()
        endforeach()
      endforeach()
    endforeach()
  endif()
  string(JOIN "\n" content ${lines})

  foreach(whitelist IN LISTS whitelists)
    if(NOT EXISTS "${whitelist}")
      continue()
    endif()
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${whitelist}")
    file(STRINGS "${whitelist}" entries)
    foreach(entry IN LISTS entries)
      string(STRIP "${entry}" entry)
      if(entry MATCHES "^GRAN_MODEL\\(([^,]+),([^,]+),([^,]+),([^,]+),([^)]+)\\)")
        # A misspelt or missing model would otherwise surface as a compiler
        # error deep inside granular_styles.cpp.
        set(index 1)
        foreach(kind normal tangential cohesion rolling surface)
          string(STRIP "${CMAKE_MATCH_${index}}" name)
          if(NOT name IN_LIST ${kind}_names AND NOT name STREQUAL "NORMAL_OFF")
            message(FATAL_ERROR "${whitelist} names ${kind} model ${name}, which no "
                                "${kind}_model_*.h declares:\n  ${entry}")
          endif()
          math(EXPR index "${index} + 1")
        endforeach()
      endif()
      # Make.sh appends a line unless grep finds it in the list already.
      string(FIND "${content}" "${entry}" found)
      if(NOT entry STREQUAL "" AND found EQUAL -1)
        string(APPEND content "\n${entry}")
      endif()
    endforeach()
  endforeach()
  soil_write_if_changed("${_soil_overlay_dir}/style_contact_model.h" "${content}\n")
endfunction()

# --- the overlaid source tree ------------------------------------------------

file(GLOB _soil_stock CONFIGURE_DEPENDS "${_soil_stock_dir}/*.h" "${_soil_stock_dir}/*.cpp")
file(GLOB _soil_ours CONFIGURE_DEPENDS "${SOIL_EXTENSION_DIR}/*.h" "${SOIL_EXTENSION_DIR}/*.cpp")
# Style headers and version_liggghts.h left by an earlier `make` in the user's
# tree are regenerated below, never taken over.
set(_soil_generated "^(style_.*|version_liggghts)\\.h$")

set(_soil_names "")
foreach(_soil_file IN LISTS _soil_ours)
  get_filename_component(_soil_name "${_soil_file}" NAME)
  list(APPEND _soil_names "${_soil_name}")
endforeach()

set(_soil_sources "")
foreach(_soil_file IN LISTS _soil_stock _soil_ours)
  get_filename_component(_soil_name "${_soil_file}" NAME)
  if(_soil_name MATCHES "${_soil_generated}")
    continue()
  endif()
  if(_soil_file IN_LIST _soil_stock)
    if(_soil_name IN_LIST _soil_names)
      message(WARNING "${SOIL_EXTENSION_DIR}/${_soil_name} replaces LIGGGHTS' own ${_soil_name}")
      continue()
    endif()
    list(APPEND _soil_names "${_soil_name}")
  endif()
  if(_soil_file STREQUAL "${_soil_stock_dir}/utils.h")
    # The rvalue stream insertion returns std::ostringstream&& since LWG 1203,
    # which cannot be cast to a non-const lvalue reference.
    _soil_overlay_copy_fixed("${_soil_file}" "static_cast< std::ostringstream & >"
                                             "static_cast< const std::ostringstream & >")
  elseif(_soil_file STREQUAL "${_soil_stock_dir}/finish.cpp")
    # Ordered comparison of a pointer with 0 is ill-formed; the test means non-null.
    _soil_overlay_copy_fixed("${_soil_file}" "lists[m]->numneigh > 0"
                                             "lists[m]->numneigh != NULL")
  else()
    configure_file("${_soil_file}" "${_soil_overlay_dir}/${_soil_name}" COPYONLY)
  endif()
  if(_soil_name MATCHES "\\.cpp$")
    list(APPEND _soil_sources "${_soil_overlay_dir}/${_soil_name}")
  endif()
endforeach()

# A file taken out of src_extension must leave the build tree too, or Make.sh
# would still find its style in it.
file(GLOB _soil_present "${_soil_overlay_dir}/*.h" "${_soil_overlay_dir}/*.cpp")
foreach(_soil_file IN LISTS _soil_present)
  get_filename_component(_soil_name "${_soil_file}" NAME)
  if(NOT _soil_name IN_LIST _soil_names AND NOT _soil_name MATCHES "${_soil_generated}")
    file(REMOVE "${_soil_file}")
  endif()
endforeach()

foreach(_soil_name Make.sh version_liggghts.txt version_liggghts_branch.txt)
  configure_file("${_soil_stock_dir}/${_soil_name}" "${_soil_overlay_dir}/${_soil_name}" COPYONLY)
endforeach()

# The tree's own `Make.sh style` writes style_<kind>.h (rewriting only those
# that change) and version_liggghts.h.
execute_process(COMMAND sh Make.sh style
                WORKING_DIRECTORY "${_soil_overlay_dir}"
                RESULT_VARIABLE _soil_rc OUTPUT_VARIABLE _soil_log ERROR_VARIABLE _soil_log)
if(NOT _soil_rc EQUAL 0)
  message(FATAL_ERROR "sh Make.sh style failed in ${_soil_overlay_dir}:\n${_soil_log}")
endif()

_soil_overlay_contact_models("${_soil_stock_dir}/style_contact_model_user.whitelist;${SOIL_EXTENSION_DIR}/style_contact_model_user.whitelist;${_soil_stock_dir}/style_contact_model_autoExamples.whitelist")

# --- the executable ------------------------------------------------------------

set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI REQUIRED COMPONENTS CXX)
# The VTK modules whose headers LIGGGHTS' dump styles include.
find_package(VTK 9 QUIET COMPONENTS CommonCore CommonDataModel CommonExecutionModel FiltersCore
             IOLegacy IOXML IOParallelXML ParallelCore ParallelMPI)
find_package(JPEG QUIET)

add_executable(liggghts-soil-overlay ${_soil_sources})
target_include_directories(liggghts-soil-overlay PRIVATE "${_soil_overlay_dir}")
set_target_properties(liggghts-soil-overlay PROPERTIES
                      CXX_STANDARD 11 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
# Optimisation comes from CMAKE_BUILD_TYPE like every other target (Release: -O3 -DNDEBUG).
target_compile_options(liggghts-soil-overlay PRIVATE ${SOIL_KERNEL_COMPILE_OPTIONS})
target_link_libraries(liggghts-soil-overlay PRIVATE MPI::MPI_CXX)
if(VTK_FOUND)
  target_compile_definitions(liggghts-soil-overlay PRIVATE LAMMPS_VTK)
  target_link_libraries(liggghts-soil-overlay PRIVATE ${VTK_LIBRARIES})
else()
  message(WARNING "VTK 9 not found: liggghts-soil-overlay is built without the */vtk dump styles.")
endif()
if(JPEG_FOUND)
  target_compile_definitions(liggghts-soil-overlay PRIVATE LAMMPS_JPEG)
  target_link_libraries(liggghts-soil-overlay PRIVATE JPEG::JPEG)
endif()
install(TARGETS liggghts-soil-overlay RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
