# SPDX-License-Identifier: GPL-2.0-or-later
# The calibration loop in miniature, on the reduced tillage scene.
soil_deck_test(calibration.two_point_miniature check_calibration_mini.py)
