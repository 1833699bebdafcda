# SPDX-License-Identifier: GPL-2.0-or-later
# Hard cases (issue 10): decks in hard/ that push the parallel-bond model to where DEM codes blow
# up, each asserting a stated bound (table in tests/README.md). Label `hard`.
foreach(subtest IN ITEMS strong_bonds reach_guard time_step stiffness_contrast released_bar impact
                         large_overlap tool_motion restart long_run non_finite periodic)
  soil_deck_test(hard.${subtest} hard/check_hard.py ${subtest})
  set_tests_properties(hard.${subtest} PROPERTIES LABELS "deck;hard")
endforeach()
# Four tillage cuts and two bins: 400 s measured on 2 cores at a load of 16.
set_tests_properties(hard.tool_motion PROPERTIES TIMEOUT 1500)
