# SPDX-License-Identifier: GPL-2.0-or-later
# Deck tests of fix damping/local: the falling sphere's closed form for two damping
# coefficients, the same trajectory wherever the fix stands among the fixes, `clear` and
# bad input.
soil_deck_test(damping_local.falling_sphere_alpha_0.3 check_falling_sphere.py 0.3)
soil_deck_test(damping_local.falling_sphere_alpha_0.7 check_falling_sphere.py 0.7)
soil_deck_test(damping_local.independent_of_fix_order check_damping_order.py 0.3)
soil_deck_test(damping_local.clear_and_bad_input check_damping_input.py)
