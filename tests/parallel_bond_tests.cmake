# SPDX-License-Identifier: GPL-2.0-or-later
# Deck tests of cohesion parallel_bond, fix parallel_bond/create and fix parallel_bond/vtk.
foreach(subtest IN ITEMS tension shear bending twist oscillation no_reform moments_off
                periodic_tension periodic_shear periodic_bending periodic_twist periodic_image)
  soil_deck_test(parallel_bond.two_sphere_${subtest} check_two_sphere.py ${subtest})
endforeach()
soil_deck_test(parallel_bond.bonded_block_mpi_and_restart check_bonded_block.py)
soil_deck_test(parallel_bond.bonded_block_periodic check_bonded_block.py periodic)
soil_deck_test(parallel_bond.migration check_bond_migration.py)
soil_deck_test(parallel_bond.bad_input check_bond_input.py)
soil_deck_test(parallel_bond.bonds_kept_or_stop check_bond_keep.py)
soil_deck_test(parallel_bond.vtk_network check_bond_vtk.py)
soil_deck_test(parallel_bond.vtk_network_periodic check_bond_vtk.py periodic)
soil_deck_test(parallel_bond.critical_step check_critical_step.py)
