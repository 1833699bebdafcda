// SPDX-License-Identifier: GPL-2.0-or-later
// fix parallel_bond/create: the explicit bonding step of a parallel-bond scene,
// and the bond bookkeeping (counts for thermo, per-atom intact-bond count,
// broken-bond log).

#ifdef FIX_CLASS

FixStyle(parallel_bond/create,FixParallelBondCreate)

#else

#ifndef SOIL_FIX_PARALLEL_BOND_CREATE_H
#define SOIL_FIX_PARALLEL_BOND_CREATE_H

#include <cstdio>
#include <vector>

#include "fix.h"
#include "parallel_bond_kernel.h"

namespace LAMMPS_NS {

class FixParallelBondCreate : public Fix {
 public:
  // Global vector f_ID[1..7], usable in thermo.
  enum Count { CREATED, INTACT, BROKEN, BROKEN_TENSION, BROKEN_SHEAR, BROKEN_BENDING,
               BROKEN_TWIST, COUNT_SIZE };

  FixParallelBondCreate(class LAMMPS *, int, char **);
  ~FixParallelBondCreate();
  int setmask();
  void init();
  void setup_pre_force(int);
  void setup(int);
  void end_of_step();
  void post_run();
  double compute_vector(int);
  void write_restart(FILE *);
  void restart(char *);
  void grow_arrays(int);
  void copy_arrays(int, int, int);
  double memory_usage();

  // --- called by the parallel-bond cohesion model ---------------------------
  // True during the one force computation in which bonds are created.
  bool creatingBonds() const { return creationPass; }
  bool bondable(int i, int j) const;
  // Largest surface gap bonded at creation, relative to r_i + r_j (-).
  double bondingGap() const { return gapFraction; }
  void resetIntactBondCounts();
  void countIntactBond(int i, int j);
  // Called only on the rank that owns the lower-tag atom of the pair.
  void recordCreatedBond() { localCounts[CREATED] += 1.0; }
  void recordBrokenBond(soilbond::BreakMode mode, int tagA, int tagB, const double *centre,
                        double maxNormalStress, double maxShearStress);

 private:
  struct BrokenBond {
    double step, time;
    double tagA, tagB;
    double centre[3];
    double mode;
    double maxNormalStress, maxShearStress;
  };
  void writeBrokenBondLog();
  double currentTime() const;                // simulated time (s), across restarts
  void globalCounts(double *totals) const;  // COUNT_SIZE totals over all ranks

  double gapFraction;      // G: bond pairs whose surface gap < G (r_i + r_j)
  bool creationDone;       // bonds were created once; never again (kept in restarts)
  bool creationPass;
  double localCounts[COUNT_SIZE];
  double restartedCounts[COUNT_SIZE];  // totals carried over from a restart file
  double restartTimeOffset;             // (s) read_restart does not restore the time
  double restartTime;                   // (s) time of the restart file; < 0: none pending
  double *intactBondCount;              // per-atom, f_ID in dump custom
  std::vector<BrokenBond> brokenBonds;  // this rank's breaks since the last write
  FILE *brokenBondLog;
};

}

#endif
#endif
