// SPDX-License-Identifier: GPL-2.0-or-later
// LIGGGHTS adapter of the Potyondy–Cundall parallel bond: shared by
// `cohesion parallel_bond` and `cohesion parallel_bond/soil`, which differ only
// in where the bond strengths come from. The physics is in parallel_bond_kernel.h;
// the settings, properties and checks of a run's setup in parallel_bond_contact_setup.h.
#ifndef SOIL_PARALLEL_BOND_CONTACT_H
#define SOIL_PARALLEL_BOND_CONTACT_H

#include <mpi.h>
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <vector>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_parallel_bond_create.h"
#include "force.h"
#include "modify.h"
#include "neighbor.h"
#include "pair_gran.h"
#include "parallel_bond_batch.h"
#include "parallel_bond_contact_setup.h"
#include "update.h"

namespace LIGGGHTS {
namespace ContactModels {

class ParallelBondCohesion : public ParallelBondSetup {
 public:
  ParallelBondCohesion(LAMMPS *lmp, IContactHistorySetup *hsetup, ContactModelBase *cmb,
                       StrengthSource source, const char *modelName)
    : ParallelBondSetup(lmp, hsetup, cmb, source, modelName), applyForces(true), bondFix(NULL),
      creating(false), stepTime(0.0)
  {
  }

  void beginPass(SurfacesIntersectData &sidata, ForceData &, ForceData &)
  {
    if (isWall) return;
    if (!comm->ghost_velocity)
      error->all(FLERR, "cohesion parallel_bond needs ghost velocities: "
                        "add 'communicate single vel yes' to the input script");
    // Looked up every pass: the fix may be defined or removed between runs.
    bondFix = static_cast<FixParallelBondCreate *>(
        modify->find_fix_style("parallel_bond/create", 0));
    creating = bondFix && bondFix->creatingBonds();
    if (bondFix) bondFix->beginForcePass(&parameters[0], ntypes);
    applyForces = sidata.computeflag;
    // Setup passes (shearupdate 0) recompute loads without advancing the bond.
    stepTime = sidata.shearupdate ? update->dt : 0.0;
  }

  // The bonds are not in LIGGGHTS' pair loop, which only creates them: they are advanced here,
  // from the fix's list, in a tight loop over contiguous state.
  void endPass(SurfacesIntersectData &, ForceData &, ForceData &)
  {
    if (isWall || !bondFix) return;
    ParallelBondStore &store = bondFix->bondStore();
    store.prepareList();
    if (!strengthFactorsChecked) checkStrengthFactors(store);
    if (store.size() == 0) return;
    if (scatter.distribution != soilbond::StrengthScatter::None)
      advanceBondsWithScatter<true>(store);
    else
      advanceBondsWithScatter<false>(store);
  }

  void surfacesIntersect(SurfacesIntersectData &sidata, ForceData &iForces, ForceData &jForces)
  {
    updateBond(sidata, iForces, jForces);
  }

  void endSurfacesIntersect(SurfacesIntersectData &, ForceData &, ForceData &) {}

  void surfacesClose(SurfacesCloseData &scdata, ForceData &iForces, ForceData &jForces)
  {
    updateBond(scdata, iForces, jForces);
  }

 private:
  // Stops the run, or breaks the bond when asked to (break_at_reach on), before an intact bond
  // leaves the distance within which its partner is a ghost atom on every rank.
  void breakOrStopAtReach(double distanceSq, double radiusSum, const soilbond::BondGeometry &geometry,
                          soilbond::BondState &state, soilbond::BondLoads &loads, int a, int b)
  {
    const double stretchRatio = std::sqrt(distanceSq) / radiusSum;
    if (breakAtReach) {
      const soilbond::RimStresses r = soilbond::rimStresses(state, geometry);
      loads = soilbond::BondLoads();
      loads.maxNormalStress = r.axial + r.bending;
      loads.maxShearStress = r.shear + r.twist;
      loads.breakMode = soilbond::BreakMode::Reach;
      soilbond::breakBond(state);
      return;
    }
    const double neededReach = 1.0 + 1.5 * (stretchRatio - 1.0) / kReachGuardFraction;
    char message[512];
    snprintf(message, sizeof(message),
             "%s: the intact bond between atoms %d and %d is stretched to %.6g x (r_i + r_j), "
             "near the %.6g x within which its partner is found on every MPI rank (ghost cutoff "
             "%.6g m): use 'communicate single vel yes cutoff %.3g' (m), or the setting "
             "'break_at_reach on' to break such bonds as mode reach",
             modelName, atom->tag[a], atom->tag[b], stretchRatio, std::sqrt(reachGuardSq),
             comm->cutghostuser, neededReach * 2.0 * maxRadius + neighbor->skin);
    error->one(FLERR, message);
  }

  void failNonFinite(const soilbond::ParticleKinematics &a, const soilbond::ParticleKinematics &b,
                     int localA, int localB)
  {
    const int tagA = atom->tag[localA], tagB = atom->tag[localB];
    char message[512];
    const bool aFinite = finite(a), bFinite = finite(b);
    snprintf(message, sizeof(message),
             "%s: non-finite position, velocity or spin at step " BIGINT_FORMAT " reached the bond "
             "between atoms %d and %d (%s): the run is unstable (time step, stiffness, or an "
             "input that produced NaN)",
             modelName, update->ntimestep, tagA, tagB,
             !aFinite && !bFinite ? "both atoms" : (!aFinite ? "the first atom" :
                                                   (!bFinite ? "the second atom" : "stored bond loads")));
    error->one(FLERR, message);
  }

  static bool finite(const soilbond::ParticleKinematics &k)
  {
    for (int d = 0; d < 3; d++)
      if (!std::isfinite(k.position[d]) || !std::isfinite(k.velocity[d]) ||
          !std::isfinite(k.angularVelocity[d]))
        return false;
    return true;
  }

  // Called for every pair LIGGGHTS finds within the contact distance: the bonding pass creates
  // the pair's bond there. Bonds are advanced in endPass, from their own list.
  void updateBond(SurfacesCloseData &data, ForceData &, ForceData &)
  {
    if (isWall || !creating || !createsBond(data)) return;
    const int *tag = atom->tag;
    ParallelBondStore &store = bondFix->bondStore();
    // A pair is met once on each rank that owns one of its atoms (newton off): i is owned.
    if (store.holdsBond(data.i, tag[data.j])) return;
    const int a = tag[data.i] < tag[data.j] ? data.i : data.j;
    const int b = a == data.i ? data.j : data.i;
    double ends[6];
    const soilbond::BondState state = soilbond::createBond(kinematics(a, b, ends, 0), kinematics(a, b, ends, 1));
    // A pure function of the IDs: every rank draws the same factor for the bond.
    const double factor = scatter.distribution != soilbond::StrengthScatter::None
                              ? soilbond::bondStrengthFactor(scatter, tag[a], tag[b])
                              : 1.0;
    const int nlocal = atom->nlocal;
    if (a < nlocal) store.addBond(a, tag[b], factor, state);
    if (b < nlocal) store.addBond(b, tag[a], factor, state);
    if (a < nlocal) bondFix->recordCreatedBond();
  }

  // Atom a (side 0) or b (side 1) of the bond between a and b as the kernel computes it: in a
  // periodic box at the bond's ends (FixParallelBondCreate::periodicBondEnds, written into ends
  // by either call), else at the atom's own position.
  soilbond::ParticleKinematics kinematics(int a, int b, double *ends, int side) const
  {
    const int i = side == 0 ? a : b;
    const double *endA, *endB;
    bondFix->bondEnds(a, b, ends, endA, endB);
    const soilbond::ParticleKinematics k = {side == 0 ? endA : endB, atom->v[i], atom->omega[i], atom->radius[i]};
    return k;
  }

  template <bool kScatter>
  void advanceBondsWithScatter(ParallelBondStore &store)
  {
    if (bending)
      twisting ? advanceBonds<true, true, kScatter>(store) : advanceBonds<true, false, kScatter>(store);
    else
      twisting ? advanceBonds<false, true, kScatter>(store) : advanceBonds<false, false, kScatter>(store);
  }

  // The bonds of the list in batches of consecutive bonds: their particles gathered into the
  // kernel's structure of arrays, their state advanced in place in the list, then applied one by
  // one; breaks, non-finite input and the reach guard take the one-bond path. A bond broken since
  // the list was built still takes its lane (the list keeps its order): its results are skipped.
  template <bool kBending, bool kTwisting, bool kScatter>
  void advanceBonds(ParallelBondStore &store)
  {
    PairGran *pair = static_cast<PairGran *>(force->pair);
    // Loop invariants in locals: the stores into double arrays below may alias double members.
    // LAMMPS allocates each per-atom 3-vector array in one block: row i is at base + 3 i, which
    // saves a pointer load per atom and array.
    double **x = atom->x, *radius = atom->radius;
    const double *position = x[0], *velocity = atom->v[0], *spin = atom->omega[0];
    double *force = atom->f[0], *torque = atom->torque[0];
    const int *type = atom->type;
    const int nlocal = atom->nlocal;
    const double dt = stepTime, guardSq = reachGuardSq;
    const soilbond::BondParameters *typePairs = &parameters[0];
    const int typeStride = ntypes + 1;
    const bool applying = applyForces, tallying = applyForces && pair->evflag;
    const bool periodic = bondFix->periodicBox();
    double ends[6];
    const soilbond::BondStateArrays states = store.stateArrays();
    const size_t total = store.size();
    for (size_t first = 0; first < total; first += soilbond::BondBatch::kCapacity) {
      const int count = static_cast<int>(std::min<size_t>(soilbond::BondBatch::kCapacity, total - first));
      for (int lane = 0; lane < count; lane++) {
        const size_t k = first + lane;
        const int a = store.atomA(k), b = store.atomB(k);
        const double *positionA = position + 3 * a, *positionB = position + 3 * b;
        if (periodic) {
          bondFix->periodicBondEnds(a, b, ends);
          positionA = ends;
          positionB = ends + 3;
        }
        const soilbond::ParticleKinematics kinematicsA = {positionA, velocity + 3 * a, spin + 3 * a, radius[a]};
        const soilbond::ParticleKinematics kinematicsB = {positionB, velocity + 3 * b, spin + 3 * b, radius[b]};
        // Without scatter the constant 1: the kernel's strength products fold away.
        batch.setLane(lane, kinematicsA, kinematicsB, typePairs[type[a] * typeStride + type[b]],
                      kScatter ? store.strengthFactor(k) : 1.0);
      }
      soilbond::advanceBondBatch<kBending, kTwisting>(batch, states, first, count, dt);
      for (int lane = 0; lane < count; lane++) {
        const size_t k = first + lane;
        if (!store.intact(k)) continue;
        const int a = store.atomA(k), b = store.atomB(k);
        const double radiusSum = radius[a] + radius[b];
        const bool beyondReach = batch.distanceSq(lane) > guardSq * radiusSum * radiusSum;
        if (!batch.holds(lane) || beyondReach) {
          finishBondInLane(lane, store, k, kScatter ? store.strengthFactor(k) : 1.0, beyondReach);
          continue;
        }
        if (!applying) continue;
        // newton off: each rank adds the bond's forces to its own atoms only.
        if (a < nlocal) {
          const double relax = pair->relax(a);
          for (int d = 0; d < 3; d++) {
            force[3 * a + d] += relax * batch.forceOnA(lane, d);
            torque[3 * a + d] += relax * batch.torqueOnA(lane, d);
          }
        }
        if (b < nlocal) {
          const double relax = pair->relax(b);
          for (int d = 0; d < 3; d++) {
            force[3 * b + d] -= relax * batch.forceOnA(lane, d);
            torque[3 * b + d] += relax * batch.torqueOnB(lane, d);
          }
        }
        if (tallying) {
          const double *endA, *endB;
          bondFix->bondEnds(a, b, ends, endA, endB);
          pair->ev_tally_xyz(a, b, nlocal, 0, 0.0, 0.0, batch.forceOnA(lane, 0), batch.forceOnA(lane, 1),
                             batch.forceOnA(lane, 2), endA[0] - endB[0], endA[1] - endB[1], endA[2] - endB[2]);
        }
      }
    }
  }

  // A lane whose bond did not simply hold: it broke, met the reach guard (beyondReach), or had
  // non-finite input. A bond the kernel broke in tension never meets the guard.
  SOILBOND_COLD void finishBondInLane(int lane, ParallelBondStore &store, size_t k, double strengthFactor,
                                      bool beyondReach)
  {
    const int a = store.atomA(k), b = store.atomB(k);
    double ends[6];
    const soilbond::ParticleKinematics kinematicsA = kinematics(a, b, ends, 0), kinematicsB = kinematics(a, b, ends, 1);
    const soilbond::BondParameters &params = pairParameters(atom->type[a], atom->type[b]);
    const soilbond::BondGeometry geometry =
        soilbond::makeBondGeometry(params.bondRadiusMultiplier, kinematicsA.radius, kinematicsB.radius);
    soilbond::BondState state = store.bondState(k);
    soilbond::BondLoads loads = batch.loads(lane);
    const bool holds = soilbond::bondHolds(state, params.strength, geometry, strengthFactor, batch.margins(lane), loads);
    if (loads.nonFinite) failNonFinite(kinematicsA, kinematicsB, a, b);
    if (holds && beyondReach)
      breakOrStopAtReach(batch.distanceSq(lane), kinematicsA.radius + kinematicsB.radius, geometry, state, loads,
                         a, b);
    // Broken here, by the kernel or at the reach: the other outcomes stopped the run above.
    store.breakBond(k);
    if (a < atom->nlocal) recordBreak(loads, kinematicsA, kinematicsB, a, b);
  }

  // A bond keeps the strength factor it was created with (restart files carry it): at the first
  // force computation of a run, every bond's factor must be the one the settings give it.
  void checkStrengthFactors(ParallelBondStore &store)
  {
    strengthFactorsChecked = true;
    const bool scattered = scatter.distribution != soilbond::StrengthScatter::None;
    const int *tag = atom->tag;
    int mismatch[2] = {0, 0};
    for (size_t k = 0; k < store.size() && !mismatch[0]; k++) {
      const int tagA = tag[store.atomA(k)], tagB = tag[store.atomB(k)];
      const double expected = scattered ? soilbond::bondStrengthFactor(scatter, tagA, tagB) : 1.0;
      if (store.strengthFactor(k) != expected) {
        mismatch[0] = tagA;
        mismatch[1] = tagB;
      }
    }
    int any[2];
    MPI_Allreduce(mismatch, any, 2, MPI_INT, MPI_MAX, world);
    if (!any[0]) return;
    char message[512];
    snprintf(message, sizeof(message),
             "%s: the bonds were created with other strength scatter settings (strength_scatter_cov, "
             "strength_weibull_modulus, strength_scatter_seed) than this run's (the bond between "
             "atoms %d and %d, for one): give the settings of the run that created them",
             modelName, any[0], any[1]);
    error->all(FLERR, message);
  }

  // In the bonding pass, a pair of the fix's group within the bonding gap.
  bool createsBond(const SurfacesCloseData &data) const
  {
    if (!bondFix->bondable(data.i, data.j)) return false;
    const double gapLimit = (1.0 + bondFix->bondingGap()) * data.radsum;
    double distanceSq = data.rsq;
    if (bondFix->periodicBox()) {
      // From the bond's ends: the pair loop's distance to a ghost image differs by rounding
      // between the two ranks, which must agree on a pair at the gap limit.
      double ends[6];
      const int *tag = atom->tag;
      const int a = tag[data.i] < tag[data.j] ? data.i : data.j;
      bondFix->periodicBondEnds(a, a == data.i ? data.j : data.i, ends);
      distanceSq = 0.0;
      for (int d = 0; d < 3; d++) distanceSq += (ends[3 + d] - ends[d]) * (ends[3 + d] - ends[d]);
    }
    return distanceSq <= gapLimit * gapLimit;
  }

  void recordBreak(const soilbond::BondLoads &loads, const soilbond::ParticleKinematics &a,
                   const soilbond::ParticleKinematics &b, int localA, int localB)
  {
    const int tagA = atom->tag[localA], tagB = atom->tag[localB];
    // Bond centre: on the centre line, midway between the two surfaces.
    double centreLine[3], distanceSq = 0.0;
    for (int d = 0; d < 3; d++) {
      centreLine[d] = b.position[d] - a.position[d];
      distanceSq += centreLine[d] * centreLine[d];
    }
    const double distance = std::sqrt(distanceSq);
    const double fromA = 0.5 * (distance + a.radius - b.radius) / distance;
    double centre[3];
    for (int d = 0; d < 3; d++) centre[d] = a.position[d] + fromA * centreLine[d];
    // Across a periodic boundary the centre may lie beyond it: logged inside the box.
    const int periodicity[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
    for (int d = 0; d < 3; d++) {
      if (periodicity[d] && centre[d] >= domain->boxhi[d]) centre[d] -= domain->prd[d];
      if (periodicity[d] && centre[d] < domain->boxlo[d]) centre[d] += domain->prd[d];
    }
    bondFix->recordBrokenBond(loads.breakMode, tagA, tagB, centre, loads.maxNormalStress,
                              loads.maxShearStress);
  }

  soilbond::BondBatch batch;  // the lanes of advanceBonds
  bool applyForces;  // the pass adds forces (LIGGGHTS' computeflag)
  FixParallelBondCreate *bondFix;
  bool creating;
  double stepTime;      // dt of this pass (s); 0 in setup passes
};

}  // namespace ContactModels
}  // namespace LIGGGHTS

#endif
