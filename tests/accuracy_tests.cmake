# SPDX-License-Identifier: GPL-2.0-or-later
# The accuracy-cost study (examples/accuracy_cost.py): its size scaling and its pipeline, and
# the calibrated presets' study (accuracy_cost.py --calibrated) on the reduced scene.
soil_deck_test(accuracy.scaled_block check_scaled_block.py)
soil_deck_test(accuracy.quick_pipeline check_accuracy_quick.py)
soil_deck_test(accuracy.calibrated_quick_pipeline check_calibrated_presets_quick.py)
