// SPDX-License-Identifier: GPL-2.0-or-later
// Registration of the extension's styles with a running LIGGGHTS instance
// (plugin build only; a source-overlay build compiles the styles in).
#ifndef SOIL_STYLE_REGISTRY_H
#define SOIL_STYLE_REGISTRY_H

namespace LAMMPS_NS { class LAMMPS; }

namespace soil {

// Adds our fix styles to this instance's Modify, and (once per process) our
// contact models and their compiled combinations to the global factories.
// Must run after every creation of Modify (LAMMPS::post_create).
__attribute__((visibility("default"))) void registerStyles(LAMMPS_NS::LAMMPS *lmp);

}

#endif
