// SPDX-License-Identifier: GPL-2.0-or-later
// LIGGGHTS adapter of the Potyondy–Cundall parallel bond: shared by
// `cohesion parallel_bond` and `cohesion parallel_bond/soil`, which differ only
// in where the bond strengths come from. The physics is in parallel_bond_kernel.h.
#ifndef SOIL_PARALLEL_BOND_CONTACT_H
#define SOIL_PARALLEL_BOND_CONTACT_H

#include <mpi.h>
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "atom.h"
#include "cohesion_model_base.h"
#include "comm.h"
#include "contact_models.h"
#include "error.h"
#include "fix_parallel_bond_create.h"
#include "fix_property_global.h"
#include "global_properties.h"
#include "modify.h"
#include "neighbor.h"
#include "parallel_bond_kernel.h"
#include "update.h"

namespace LIGGGHTS {
namespace ContactModels {

class ParallelBondCohesion : public CohesionModelBase {
 public:
  enum StrengthSource { STRENGTH_FROM_BOND_PROPERTIES, STRENGTH_FROM_SOIL_PROPERTIES };

  ParallelBondCohesion(LAMMPS *lmp, IContactHistorySetup *hsetup, ContactModelBase *cmb,
                       StrengthSource source, const char *modelName)
    : CohesionModelBase(lmp, hsetup, cmb), strengthSource(source), modelName(modelName),
      isWall(cmb->is_wall()), historyOffset(-1), bending(true), twisting(true),
      criticalTimeStepError(true), tensionCutoff(true), mohrCoulomb(false), ntypes(0),
      bondFix(NULL), creating(false), stepTime(0.0)
  {
    if (isWall) return;  // bonds join particles only: no wall history
    // Stored in the frame of the lower-tag atom, so no entry flips with pair order.
    historyOffset = hsetup->add_history_value("parallelBondStatus", "0");
    for (int k = 1; k < soilbond::BondState::kHistorySize; k++) {
      char name[64];
      snprintf(name, sizeof(name), "parallelBondState%d", k);
      hsetup->add_history_value(name, "0");
    }
    cmb->add_history_offset("parallel_bond", historyOffset);
  }

  void registerSettings(Settings &settings)
  {
    settings.registerOnOff("bending", bending, true);
    settings.registerOnOff("twisting", twisting, true);
    settings.registerOnOff("critical_timestep_error", criticalTimeStepError, true);
    if (strengthSource == STRENGTH_FROM_SOIL_PROPERTIES) {
      settings.registerOnOff("tension_cutoff", tensionCutoff, true);
      settings.registerOnOff("mohr_coulomb", mohrCoulomb, false);
    }
  }

  void postSettings(IContactHistorySetup *, ContactModelBase *) {}

  void connectToProperties(PropertyRegistry &registry)
  {
    if (isWall) return;
    ntypes = atom->ntypes;
    parameters.assign((ntypes + 1) * (ntypes + 1), soilbond::BondParameters());
    double **radiusMultiplier = connectPairProperty(registry, "bondRadiusMultiplier");
    double **normalStiffness = connectPairProperty(registry, "bondNormalStiffness");
    double **shearStiffness = connectPairProperty(registry, "bondShearStiffness");
    for (int a = 1; a <= ntypes; a++)
      for (int b = 1; b <= ntypes; b++) {
        soilbond::BondParameters &p = pairParameters(a, b);
        p.bondRadiusMultiplier = radiusMultiplier[a][b];
        p.bondNormalStiffness = normalStiffness[a][b];
        p.bondShearStiffness = shearStiffness[a][b];
        p.bending = bending;
        p.twisting = twisting;
      }
    if (strengthSource == STRENGTH_FROM_BOND_PROPERTIES)
      connectBondStrengths(registry);
    else
      connectSoilStrengths(registry);
    for (int a = 1; a <= ntypes; a++)
      for (int b = 1; b <= ntypes; b++) {
        const char *problem = soilbond::validateBondParameters(pairParameters(a, b));
        if (problem) failForTypePair(problem, a, b);
      }
    checkReachAndTimeStep();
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
    if (bondFix) bondFix->resetIntactBondCounts();
    // Setup passes (shearupdate 0) recompute loads without advancing the bond.
    stepTime = sidata.shearupdate ? update->dt : 0.0;
  }

  void endPass(SurfacesIntersectData &, ForceData &, ForceData &) {}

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
  soilbond::BondParameters &pairParameters(int a, int b)
  {
    return parameters[a * (ntypes + 1) + b];
  }

  double **connectPairProperty(PropertyRegistry &registry, const char *name)
  {
    pendingPropertyName() = name;
    registry.registerProperty(name, &createPairProperty);
    double **values = NULL;
    registry.connect(name, values, modelName);
    return values;
  }

  // The registry's creators receive no name; the one being created is the one
  // connectPairProperty is registering.
  static MatrixProperty *createPairProperty(PropertyRegistry &registry, const char *caller,
                                            bool sanityChecks)
  {
    return MODEL_PARAMS::createPerTypePairProperty(registry, pendingPropertyName(), caller,
                                                   sanityChecks);
  }
  static const char *&pendingPropertyName()
  {
    static const char *name = "";
    return name;
  }

  void connectBondStrengths(PropertyRegistry &registry)
  {
    double **normalStrength = connectPairProperty(registry, "bondNormalStrength");
    double **shearStrength = connectPairProperty(registry, "bondShearStrength");
    for (int a = 1; a <= ntypes; a++)
      for (int b = 1; b <= ntypes; b++) {
        soilbond::BondStrengths &s = pairParameters(a, b).strength;
        s.bondNormalStrength = normalStrength[a][b];
        s.bondShearStrength = shearStrength[a][b];
        s.bondShearFriction = 0.0;
      }
  }

  void connectSoilStrengths(PropertyRegistry &registry)
  {
    const char *duplicates[] = {"bondNormalStrength", "bondShearStrength"};
    for (int k = 0; k < 2; k++)
      if (propertyDefined(duplicates[k])) {
        std::string message = std::string("cohesion parallel_bond/soil takes its strengths from "
                                          "soilCohesion and soilFrictionAngle: remove the fix "
                                          "property/global ") + duplicates[k] +
                              " (one source of truth)";
        error->all(FLERR, message.c_str());
      }
    if (mohrCoulomb && !tensionCutoff)
      error->all(FLERR, "cohesion parallel_bond/soil: 'mohr_coulomb on' needs 'tension_cutoff on' "
                        "(the Mohr-Coulomb rule takes its tensile strength from c cot(phi))");
    const soilbond::SoilStrengthRule rule =
        mohrCoulomb ? soilbond::SoilStrengthRule::MohrCoulomb
                    : (tensionCutoff ? soilbond::SoilStrengthRule::TensionCutoff
                                     : soilbond::SoilStrengthRule::Cohesion);
    double **cohesion = connectPairProperty(registry, "soilCohesion");
    double **frictionAngle = connectPairProperty(registry, "soilFrictionAngle");
    const bool hasTensile = propertyDefined("soilTensileStrength");
    double **tensile = hasTensile ? connectPairProperty(registry, "soilTensileStrength") : NULL;
    for (int a = 1; a <= ntypes; a++)
      for (int b = 1; b <= ntypes; b++) {
        soilbond::SoilProperties soil = {cohesion[a][b], frictionAngle[a][b], hasTensile,
                                         hasTensile ? tensile[a][b] : 0.0};
        const char *problem = soilbond::validateSoilProperties(rule, soil);
        if (problem) failForTypePair(problem, a, b);
        pairParameters(a, b).strength = soilbond::soilBondStrengths(rule, soil);
      }
  }

  // The per-type-pair fix property/global NAME, or NULL (absent is an answer, not an error).
  FixPropertyGlobal *findPairProperty(const char *name)
  {
    return static_cast<FixPropertyGlobal *>(modify->find_fix_property(
        name, "property/global", "peratomtypepair", 0, 0, modelName, false));
  }

  bool propertyDefined(const char *name) { return findPairProperty(name) != NULL; }

  void failForTypePair(const char *problem, int a, int b)
  {
    char message[512];
    snprintf(message, sizeof(message), "%s, atom types %d-%d: %s", modelName, a, b,
             problem);
    error->all(FLERR, message);
  }

  // Contact spring (N/m) of hooke/stiffness, which acts in parallel with the
  // bond; 0 for models whose stiffness follows from the overlap (hooke, hertz).
  double contactStiffness(const char *name, int a, int b)
  {
    FixPropertyGlobal *fix = findPairProperty(name);
    return fix ? fix->compute_array(a - 1, b - 1) : 0.0;
  }

  // Widens the neighbour reach just as far as an intact bond can stretch, and
  // checks the time step against the bonded pair's stiffest vibration.
  void checkReachAndTimeStep()
  {
    double localRange[3] = {1e300, 1e300, 0.0};  // min radius, min mass, -max radius
    const int nlocal = atom->nlocal;
    for (int i = 0; i < nlocal; i++) {
      localRange[0] = std::min(localRange[0], atom->radius[i]);
      localRange[1] = std::min(localRange[1], atom->rmass[i]);
      localRange[2] = std::min(localRange[2], -atom->radius[i]);
    }
    double range[3];
    MPI_Allreduce(localRange, range, 3, MPI_DOUBLE, MPI_MIN, world);
    if (range[0] >= 1e300) return;  // no particles yet: checked again at the next run
    const double minRadius = range[0], minMass = range[1], maxRadius = -range[2];

    const double inertia = 0.4 * minMass * minRadius * minRadius;
    const soilbond::BondedPairInertia pair = {minMass, minMass, inertia, inertia, minRadius,
                                              minRadius};
    double maxStretch = 0.0;
    double criticalStep = 1e300;
    for (int a = 1; a <= ntypes; a++)
      for (int b = 1; b <= ntypes; b++) {
        const soilbond::BondParameters &p = pairParameters(a, b);
        maxStretch = std::max(maxStretch, soilbond::maxIntactStretch(p));
        criticalStep = std::min(criticalStep,
                                soilbond::bondCriticalTimeSteps(pair, contactStiffness("kn", a, b),
                                                                contactStiffness("kt", a, b), p)
                                    .critical);
      }

    const FixParallelBondCreate *fix = static_cast<FixParallelBondCreate *>(
        modify->find_fix_style("parallel_bond/create", 0));
    const double gap = fix ? fix->bondingGap() : 0.0;
    // Furthest intact bond: created at (1+G)(r_i+r_j), stretched by maxStretch.
    // Beyond that the kernel breaks it in tension, so no bonded partner can
    // leave the reach without its bond being broken and logged first.
    const double excess = gap + maxStretch / (2.0 * minRadius);
    const double contactFactor = 1.0 + 1.2 * excess + 1e-3;
    neighbor->register_contact_dist_factor(contactFactor);
    const double neededSkin = (neighbor->contactDistanceFactor - 1.0) * 2.0 * maxRadius;
    if (neighbor->skin < neededSkin) {
      char message[512];
      snprintf(message, sizeof(message),
               "%s: neighbor skin %g m is below the reach of the bonds, %g m "
               "(bonding gap and largest intact stretch): use 'neighbor %g bin' or larger",
               modelName, neighbor->skin, neededSkin, neededSkin);
      error->all(FLERR, message);
    }
    if (update->dt > criticalStep) {
      char message[512];
      snprintf(message, sizeof(message),
               "%s: time step %g s is above the critical time step of the bonded "
               "particles, %g s (smallest particle; bond and contact springs in translation, "
               "bond springs in rotation)",
               modelName, update->dt, criticalStep);
      if (criticalTimeStepError)
        error->all(FLERR, message);
      else if (comm->me == 0)
        error->warning(FLERR, message);
    }
  }

  void updateBond(SurfacesCloseData &data, ForceData &iForces, ForceData &jForces)
  {
    if (isWall) return;
    double *history = data.contact_history + historyOffset;
    const soilbond::BondStatus status =
        static_cast<soilbond::BondStatus>(static_cast<int>(history[soilbond::kHistoryStatus]));
    if (status == soilbond::BondStatus::Broken) return;
    if (status == soilbond::BondStatus::NoBond && !creating) return;

    const int i = data.i, j = data.j;
    const int *tag = atom->tag;
    // The lower tag is A on every rank, so ranks sharing a bond agree bit for bit.
    const bool iIsA = tag[i] < tag[j];
    const int a = iIsA ? i : j, b = iIsA ? j : i;
    const soilbond::ParticleKinematics kinematicsA = {atom->x[a], atom->v[a], atom->omega[a],
                                                      atom->radius[a]};
    const soilbond::ParticleKinematics kinematicsB = {atom->x[b], atom->v[b], atom->omega[b],
                                                      atom->radius[b]};
    const bool ownsBond = a < atom->nlocal;

    soilbond::BondState state;
    if (status == soilbond::BondStatus::NoBond) {
      const double gapLimit = (1.0 + bondFix->bondingGap()) * data.radsum;
      if (!bondFix->bondable(i, j) || data.rsq > gapLimit * gapLimit) return;
      state = soilbond::createBond(kinematicsA, kinematicsB);
      if (ownsBond) bondFix->recordCreatedBond();
    } else {
      state = soilbond::BondState::fromHistory(history);
    }

    const soilbond::BondParameters &params = pairParameters(data.itype, data.jtype);
    const soilbond::BondGeometry geometry =
        soilbond::makeBondGeometry(params.bondRadiusMultiplier, kinematicsA.radius,
                                   kinematicsB.radius);
    const soilbond::BondLoads loads =
        soilbond::advanceBond(state, params, geometry, stepTime, kinematicsA, kinematicsB);
    state.toHistory(history);

    if (loads.breakMode != soilbond::BreakMode::None) {
      if (data.contact_flags) *data.contact_flags &= ~CONTACT_COHESION_MODEL;
      if (ownsBond && bondFix) recordBreak(loads, kinematicsA, kinematicsB, tag[a], tag[b]);
      return;
    }

    ForceData &forcesA = iIsA ? iForces : jForces;
    ForceData &forcesB = iIsA ? jForces : iForces;
    const double force[3] = {loads.forceOnA.x, loads.forceOnA.y, loads.forceOnA.z};
    const double torqueA[3] = {loads.torqueOnA.x, loads.torqueOnA.y, loads.torqueOnA.z};
    const double torqueB[3] = {loads.torqueOnB.x, loads.torqueOnB.y, loads.torqueOnB.z};
    for (int d = 0; d < 3; d++) {
      forcesA.delta_F[d] += force[d];
      forcesB.delta_F[d] -= force[d];
      forcesA.delta_torque[d] += torqueA[d];
      forcesB.delta_torque[d] += torqueB[d];
    }
    data.has_force_update = true;
    // Keeps the pair's history through neighbour-list rebuilds.
    if (data.contact_flags) *data.contact_flags |= CONTACT_COHESION_MODEL;
    if (bondFix) bondFix->countIntactBond(i, j);
  }

  void recordBreak(const soilbond::BondLoads &loads, const soilbond::ParticleKinematics &a,
                   const soilbond::ParticleKinematics &b, int tagA, int tagB)
  {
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
    bondFix->recordBrokenBond(loads.breakMode, tagA, tagB, centre, loads.maxNormalStress,
                              loads.maxShearStress);
  }

  const StrengthSource strengthSource;
  const char *modelName;
  const bool isWall;
  int historyOffset;
  bool bending, twisting;      // moment transmission (settings)
  bool criticalTimeStepError;  // off: a time step above critical only warns
  bool tensionCutoff, mohrCoulomb;  // strength rule of parallel_bond/soil
  int ntypes;
  std::vector<soilbond::BondParameters> parameters;  // per type pair
  FixParallelBondCreate *bondFix;
  bool creating;
  double stepTime;  // dt of this pass (s); 0 in setup passes
};

}  // namespace ContactModels
}  // namespace LIGGGHTS

#endif
