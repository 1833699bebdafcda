// SPDX-License-Identifier: GPL-2.0-or-later
// fix parallel_bond/vtk: the intact parallel bonds as VTK XML poly-data lines for
// ParaView (one .vtp piece per rank, a .pvtp and a .pvd time series from rank 0).

#ifdef FIX_CLASS

FixStyle(parallel_bond/vtk,FixParallelBondVtk)

#else

#ifndef SOIL_FIX_PARALLEL_BOND_VTK_H
#define SOIL_FIX_PARALLEL_BOND_VTK_H

#include <string>
#include <vector>

#include "fix.h"

namespace LAMMPS_NS {

class FixParallelBondVtk : public Fix {
 public:
  FixParallelBondVtk(class LAMMPS *, int, char **);
  int setmask();
  void init();
  void setup(int);
  void end_of_step();
  void write_restart(FILE *);
  void restart(char *);

 private:
  // One intact bond: the end points (A the lower atom ID) and what is written per line.
  struct BondLine {
    int tagA, tagB;
    double pointA[3], pointB[3];
    double normalForce;   // F̄_n (N), tension positive
    double shearForce;    // |F̄_s| (N)
    double sigmaRatio;    // σ_max/σ̄_c (-), tensile peak stress over normal strength
    double tauRatio;      // τ_max/τ̄_c (-), shear peak stress over shear strength
    double strengthFactor;  // the bond's own factor on σ̄_c and c̄ (-); 1 without scatter
  };
  void collectBonds(std::vector<BondLine> &lines);
  void writePiece(const std::vector<BondLine> &lines) const;
  void writeCollection() const;
  std::string piecePath(int step, int rank, bool withDirectory) const;

  std::string prefix;               // path prefix of every file written
  class PairGran *pair;
  class FixParallelBondCreate *bondFix;
  std::vector<double> writtenTimes; // (s) of the frames so far, with their steps below
  std::vector<int> writtenSteps;
  double simulatedTime() const;     // (s), continued across a restart file
  bigint restartStep;               // step and time (s) the restart file read was written at
  double restartTime;
  double clockOffset;               // (s) added to LIGGGHTS' clock after read_restart
  bool clockPending;                // the offset is set at the first setup after read_restart
};

}

#endif
#endif
