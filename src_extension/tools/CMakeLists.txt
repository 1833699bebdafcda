# SPDX-License-Identifier: GPL-2.0-or-later
# soil-blade: STL generator for the tillage blade; the geometry is a library so unit tests can link it.

add_library(soil_blade_geometry STATIC blade_geometry.cpp)
target_include_directories(soil_blade_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(soil_blade_geometry PUBLIC cxx_std_17)

add_executable(soil-blade soil_blade_main.cpp)
target_link_libraries(soil-blade PRIVATE soil_blade_geometry)

install(TARGETS soil-blade RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
