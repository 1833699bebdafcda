# SPDX-License-Identifier: GPL-2.0-or-later
# Deck tests of LIGGGHTS' rolling resistance with both bond models.
soil_deck_test(rolling.bonded_pair_parallel_bond check_rolling.py parallel_bond)
soil_deck_test(rolling.bonded_pair_parallel_bond_soil check_rolling.py parallel_bond/soil)
soil_deck_test(rolling.deck_inputs check_rolling.py deck_inputs)
