# SPDX-License-Identifier: GPL-2.0-or-later
# Deck tests of the per-bond strength scatter of cohesion parallel_bond and parallel_bond/soil
# (included by tests/CMakeLists.txt; the unit test is unit/test_strength_scatter.cpp).
foreach(subtest IN ITEMS two_sphere soil block vtk bad_input)
  soil_deck_test(strength_scatter.${subtest} check_strength_scatter.py ${subtest})
endforeach()
