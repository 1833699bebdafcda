# SPDX-License-Identifier: GPL-2.0-or-later
# Deck tests of cohesion parallel_bond and fix parallel_bond/create.
foreach(subtest IN ITEMS tension shear bending twist oscillation no_reform moments_off)
  soil_deck_test(parallel_bond.two_sphere_${subtest} check_two_sphere.py ${subtest})
endforeach()
