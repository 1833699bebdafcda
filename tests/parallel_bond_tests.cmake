# SPDX-License-Identifier: GPL-2.0-or-later
# Deck tests of cohesion parallel_bond and fix parallel_bond/create.
