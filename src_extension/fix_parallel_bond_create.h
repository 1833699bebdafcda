// SPDX-License-Identifier: GPL-2.0-or-later
// fix parallel_bond/create: the explicit bonding step of a parallel-bond scene,
// the bonds themselves (records that move with their atoms, parallel_bond_store.h)
// and their bookkeeping (counts for thermo, per-atom intact-bond count, broken-bond log).

#ifdef FIX_CLASS

FixStyle(parallel_bond/create,FixParallelBondCreate)

#else

#ifndef SOIL_FIX_PARALLEL_BOND_CREATE_H
#define SOIL_FIX_PARALLEL_BOND_CREATE_H

#include <cstdio>
#include <string>
#include <vector>

#include "atom.h"
#include "domain.h"
#include "fix.h"
#include "parallel_bond_kernel.h"
#include "parallel_bond_store.h"

namespace LAMMPS_NS {

class FixParallelBondCreate : public Fix {
 public:
  // Global vector f_ID[1..8], usable in thermo.
  enum Count { CREATED, INTACT, BROKEN, BROKEN_TENSION, BROKEN_SHEAR, BROKEN_BENDING,
               BROKEN_TWIST, BROKEN_REACH, COUNT_SIZE };

  FixParallelBondCreate(class LAMMPS *, int, char **);
  ~FixParallelBondCreate();
  int setmask();
  void init();
  void setup_pre_force(int);
  void pre_force(int);
  void setup(int);
  void setup_pre_exchange();
  void pre_exchange();
  void post_integrate();
  void end_of_step();
  void post_run();
  void pre_delete(bool);
  int modify_param(int, char **);
  double compute_vector(int);
  void write_restart(FILE *);
  void restart(char *);
  void grow_arrays(int);
  void copy_arrays(int, int, int);
  int pack_exchange(int, double *);
  int unpack_exchange(int, double *);
  int pack_comm(int, int *, double *, int, int *);
  void unpack_comm(int, int, double *);
  int pack_restart(int, double *);
  void unpack_restart(int, int);
  int size_restart(int);
  int maxsize_restart();
  double memory_usage();

  // --- for other fixes -------------------------------------------------------
  // Bond radius multiplier, stiffnesses and strengths of a type pair, as the model uses them
  // (valid once a force computation has run). With strength scatter a bond's own strengths are
  // these times its factor (ParallelBondStore::strengthFactor).
  const soilbond::BondParameters &bondParameters(int itype, int jtype) const;
  // The bonds, and the list of them the last force computation advanced.
  ParallelBondStore &bondStore() { return store; }

  // --- the positions a bond is computed from ----------------------------------
  // True in a box periodic in any direction: bonds are then computed from owner coordinates.
  bool periodicBox() const { return periodic; }
  // Periodic box only: the two centres of the bond between atoms a and b (local indices, a the
  // lower ID), as ends[0..2] and ends[3..5]: a's owner coordinates, and b's owner coordinates
  // shifted by the box lengths that bring them nearest a's (the minimum image). Owner coordinates
  // carry the same bits on every rank (a ghost's are sent unshifted), and the shift is a
  // function of them alone, so every rank computes a bond across the boundary alike.
  void periodicBondEnds(int a, int b, double *ends) const
  {
    const double *pa = &ownerPositions[3 * static_cast<size_t>(a)];
    const double *pb = &ownerPositions[3 * static_cast<size_t>(b)];
    const int periodicity[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
    for (int d = 0; d < 3; d++) {
      const double length = domain->prd[d], delta = pb[d] - pa[d];
      ends[d] = pa[d];
      ends[3 + d] = pb[d];
      if (periodicity[d] && delta > 0.5 * length) ends[3 + d] = pb[d] - length;
      if (periodicity[d] && delta < -0.5 * length) ends[3 + d] = pb[d] + length;
    }
  }

  // The two centres the bond between atoms a and b is computed from: their positions, or in a
  // periodic box periodicBondEnds (written into ends).
  void bondEnds(int a, int b, double *ends, const double *&endA, const double *&endB) const
  {
    if (!periodic) {
      endA = atom->x[a];
      endB = atom->x[b];
      return;
    }
    periodicBondEnds(a, b, ends);
    endA = ends;
    endB = ends + 3;
  }

  // --- called by the parallel-bond cohesion model ---------------------------
  // True during the one force computation in which bonds are created.
  bool creatingBonds() const { return creationPass; }
  // True until that force computation has run (it is kept in restart files).
  bool bondsToCreate() const { return !creationDone; }
  bool bondable(int i, int j) const;
  // Largest surface gap bonded at creation, relative to r_i + r_j (-).
  double bondingGap() const { return gapFraction; }
  // Start of a force computation: the model's per-type-pair parameters, and a new count.
  void beginForcePass(const soilbond::BondParameters *parameters, int ntypes);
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
  void shareOwnerPositions();
  void openBrokenBondLog();
  void checkFiniteMotion() const;
  double currentTime() const;          // simulated time (s), across restarts
  const double *globalCounts();        // COUNT_SIZE totals over all ranks, once per force pass

  double gapFraction;      // G: bond pairs whose surface gap < G (r_i + r_j)
  bool creationDone;       // bonds were created once; never again (kept in restarts)
  bool creationPass;
  bool logging;            // a broken-bond log was asked for (the same on every rank)
  const soilbond::BondParameters *modelParameters;  // (ntypes+1)^2, the model's
  int modelTypes;
  long forcePasses;        // force computations so far: when the cached totals are stale
  long totalsPass;         // the pass the cached totals belong to (-1: none)
  std::string logPath;     // the broken-bond log file
  long logRowsKept;        // rows of the existing log a restarted run keeps; -1: a new log
  double totals[COUNT_SIZE];
  double localCounts[COUNT_SIZE];
  double restartedCounts[COUNT_SIZE];  // totals carried over from a restart file
  double restartTimeOffset;             // (s) read_restart does not restore the time
  double restartTime;                   // (s) time of the restart file; < 0: none pending
  ParallelBondStore store;
  bool periodic;                        // the box is periodic in some direction
  bool deleteBonds;                     // fix_modify delete_bonds yes: unfix may delete intact bonds
  std::vector<double> ownerPositions;   // periodic box only: 3 per owned and ghost atom
  std::vector<BrokenBond> brokenBonds;  // this rank's breaks since the last write
  FILE *brokenBondLog;
};

}

#endif
#endif
