// SPDX-License-Identifier: GPL-2.0-or-later
// Interposes LAMMPS::post_create so that our styles are registered after every
// creation of Modify (at start-up and after the `clear` command). Linked into
// the launcher (exported from the executable) and into the LD_PRELOAD library.
#include <dlfcn.h>
#include <cstdio>
#include <cstdlib>

// The class must be declared with default visibility for our definition of
// its member to be exported under -fvisibility=hidden.
#pragma GCC visibility push(default)
#include "lammps.h"
#pragma GCC visibility pop
#include "soil_style_registry.h"

namespace {
typedef void (*PostCreateFunction)(LAMMPS_NS::LAMMPS *);

PostCreateFunction libraryPostCreate()
{
  static PostCreateFunction next = 0;
  if (!next) {
    // Itanium ABI: a non-virtual member function takes `this` as its first argument.
    void *symbol = dlsym(RTLD_NEXT, "_ZN9LAMMPS_NS6LAMMPS11post_createEv");
    if (!symbol) {
      std::fprintf(stderr, "liggghts-soil: LAMMPS::post_create not found in libliggghts (%s)\n",
                   dlerror());
      std::abort();
    }
    next = reinterpret_cast<PostCreateFunction>(symbol);
  }
  return next;
}
}  // namespace

void LAMMPS_NS::LAMMPS::post_create()
{
  libraryPostCreate()(this);
  soil::registerStyles(this);
}
