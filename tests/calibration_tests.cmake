# SPDX-License-Identifier: GPL-2.0-or-later
# The calibration loop in miniature, on the reduced tillage scene.
soil_deck_test(calibration.two_point_miniature check_calibration_mini.py)
# The shear stage: its search on known responses, the strength scale it sets,
# and calibrate.py --stage shear in miniature.
soil_deck_test(calibration.shear_search check_shear_calibration.py search)
soil_deck_test(calibration.shear_strength_scale check_shear_calibration.py scale)
soil_deck_test(calibration.shear_stage_miniature check_shear_calibration.py mini)
