# SPDX-License-Identifier: GPL-2.0-or-later
# The accuracy-cost study (examples/accuracy_cost.py): its size scaling and its pipeline, and
# the calibrated presets' study (accuracy_cost.py --calibrated) on the reduced scene.
soil_deck_test(accuracy.scaled_block check_scaled_block.py)
soil_deck_test(accuracy.quick_pipeline check_accuracy_quick.py)
soil_deck_test(accuracy.calibrated_quick_pipeline check_calibrated_presets_quick.py)
# What carries the size dependence (examples/size_dependence.py) on the reduced scene.
soil_deck_test(accuracy.size_dependence_quick check_size_dependence_quick.py)
# The longest tests of the accuracy studies: a COST makes CTest start them first in a fresh clone (no
# timing data yet), so that they do not run alone at the end of a parallel run.
set_tests_properties(accuracy.calibrated_quick_pipeline accuracy.quick_pipeline accuracy.size_dependence_quick
                     PROPERTIES COST 150)
