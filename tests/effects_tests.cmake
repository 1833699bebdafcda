# SPDX-License-Identifier: GPL-2.0-or-later
# Deck tests of the switchable effects (rolling resistance with both bond models) and of
# fix parallel_bond/vtk.
soil_deck_test(rolling.bonded_pair_parallel_bond check_rolling.py parallel_bond)
soil_deck_test(rolling.bonded_pair_parallel_bond_soil check_rolling.py parallel_bond/soil)
soil_deck_test(rolling.deck_inputs check_rolling.py deck_inputs)
soil_deck_test(parallel_bond.vtk_network check_bond_vtk.py)
