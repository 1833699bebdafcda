# SPDX-License-Identifier: GPL-2.0-or-later
# Deck test of the soil-bin tillage scene (examples/run_tillage.py --reduced),
# with its soil response (furrow, disturbed area, rupture distance, pictures).
# Needs SOIL_BLADE and SOIL_UEE (paths of soil-blade and soil-uee) in the
# deck-test environment besides SOIL_LAUNCHER.
soil_deck_test(tillage.reduced_scene check_tillage_reduced.py)
# The soil response's geometry on synthetic particle sets with exact answers
# (plain Python with numpy and VTK, no LIGGGHTS run).
soil_deck_test(tillage.soil_response_geometry check_soil_response.py)
# The decks' resolution presets (-var preset) on the bin stage of a small bin.
soil_deck_test(tillage.presets check_presets.py)
# The wide-blade slice (run_tillage.py --scene wide-slice) on the reduced scene: periodic in y,
# the blade spanning it, the draught beside the UEE wide, bonds across the y boundary.
soil_deck_test(tillage.wide_slice check_tillage_wide_slice.py)
# A reduced cut killed half way (SIGKILL to the whole job) and continued with
# run_tillage.py --resume, against the same cut uninterrupted; the refusals.
soil_deck_test(tillage.resume check_tillage_resume.py)
# Tools from STL files and rigs before any LIGGGHTS run: reading, every kind of bad tool
# refused with its message and nothing overwritten, the bin sized from the tool.
soil_deck_test(tillage.tool_input check_tool_input.py)
# A millimetre binary STL tool and a symmetric two-tine rig pulled through the reduced scene.
soil_deck_test(tillage.tools_reduced check_tillage_tools.py)
