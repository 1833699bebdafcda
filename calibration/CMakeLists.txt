# SPDX-License-Identifier: GPL-2.0-or-later
# Universal Earthmoving Equation library and the soil-uee command (no LIGGGHTS dependency).

add_library(soil_uee STATIC uee/universal_earthmoving.cpp)
target_include_directories(soil_uee PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/uee)
target_compile_features(soil_uee PUBLIC cxx_std_17)

add_executable(soil-uee uee/soil_uee_main.cpp)
target_link_libraries(soil-uee PRIVATE soil_uee)

install(TARGETS soil-uee RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
