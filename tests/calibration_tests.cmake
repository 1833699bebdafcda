# SPDX-License-Identifier: GPL-2.0-or-later
# The K_n calibration: its stopping rule on known responses, bad input, and the
# default pipeline (K_n stage and direct-shear check) on the reduced scene from a
# fresh clone; the per-preset K_n* where the decks read it.
soil_deck_test(calibration.stopping_rule check_calibration_mini.py stopping)
soil_deck_test(calibration.bad_input check_calibration_mini.py bad_input)
soil_deck_test(calibration.two_point_miniature check_calibration_mini.py mini)
soil_deck_test(calibration.preset_stiffness check_preset_stiffness.py)
# The shear stage: its search on known responses, the strength scale it sets,
# and calibrate.py --stage shear in miniature.
soil_deck_test(calibration.shear_search check_shear_calibration.py search)
soil_deck_test(calibration.shear_strength_scale check_shear_calibration.py scale)
soil_deck_test(calibration.shear_stage_miniature check_shear_calibration.py mini)
# The sensitivity table's machinery on a tiny scene.
soil_deck_test(calibration.sensitivity_tiny check_sensitivity.py)
# Its solver for a combination that meets the draught, phi and c together, on known
# linear responses (no LIGGGHTS).
soil_deck_test(calibration.sensitivity_solve check_sensitivity_solve.py)
