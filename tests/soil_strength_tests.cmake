# SPDX-License-Identifier: GPL-2.0-or-later
# Deck tests of cohesion parallel_bond/soil (included by tests/CMakeLists.txt):
# two-sphere closed-form breaks of each strength rule, the Mohr-Coulomb shear
# break against the bond's compressive stress, bad inputs, and the small
# virtual direct-shear example end to end.
soil_deck_test(parallel_bond_soil.tension_break_per_rule check_soil_strength.py tension)
soil_deck_test(parallel_bond_soil.shear_break_mohr_coulomb check_soil_strength.py shear)
soil_deck_test(parallel_bond_soil.bad_inputs check_soil_strength.py bad_inputs)
soil_deck_test(direct_shear.small_pipeline check_direct_shear_small.py)
