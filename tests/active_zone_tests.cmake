# SPDX-License-Identifier: GPL-2.0-or-later
# Deck test of fix active_zone/mesh on the reduced tillage scene (zone on and
# off, 1 and 2 ranks) and of its bad input. Needs SOIL_BLADE and SOIL_UEE.
soil_deck_test(active_zone.reduced_scene check_active_zone.py)
# The travelling window (rest keywords) in a small bonded cut, 2 and 4 ranks.
soil_deck_test(active_zone.window_cut check_active_zone_window.py)
# Several meshes (a rig): the distance to the nearest mesh box, 1 and 2 ranks.
soil_deck_test(active_zone.several_meshes check_active_zone_meshes.py)
