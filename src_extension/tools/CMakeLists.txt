# SPDX-License-Identifier: GPL-2.0-or-later
# soil-blade: STL generator for the tillage blade; soil-tool: the library of tillage tools (blade,
# chisel tine, sweep, subsoiler). The geometry is in libraries so unit tests can link it.

add_library(soil_blade_geometry STATIC blade_geometry.cpp)
target_include_directories(soil_blade_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(soil_blade_geometry PUBLIC cxx_std_17)

add_library(soil_tool_geometry STATIC tool_geometry.cpp)
target_link_libraries(soil_tool_geometry PUBLIC soil_blade_geometry)

add_executable(soil-blade soil_blade_main.cpp)
target_link_libraries(soil-blade PRIVATE soil_blade_geometry)

add_executable(soil-tool soil_tool_main.cpp)
target_link_libraries(soil-tool PRIVATE soil_tool_geometry)

install(TARGETS soil-blade soil-tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
