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
#include "domain.h"
#include "error.h"
#include "fix_parallel_bond_create.h"
#include "force.h"
#include "fix_property_global.h"
#include "global_properties.h"
#include "modify.h"
#include "neighbor.h"
#include "pair_gran.h"
#include "parallel_bond_batch.h"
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
      criticalTimeStepError(true), breakAtReach(false), tensionCutoff(true), mohrCoulomb(false),
      scatterCovSetting(0.0), weibullModulusSetting(0.0), scatterSeedSetting(0.0),
      scatter(soilbond::StrengthScatterParameters()), strengthFactorSlot(-1),
      ntypes(0), applyForces(true), bondFix(NULL), creating(false), dormantGroupBit(0),
      reachGuardSq(0.0),
      stepTime(0.0)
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
    settings.registerOnOff("break_at_reach", breakAtReach, false);
    // 0 is "no scatter" (LIGGGHTS' model settings are on/off, yes/no or numbers).
    settings.registerDoubleSetting("strength_scatter_cov", scatterCovSetting, 0.0);
    settings.registerDoubleSetting("strength_weibull_modulus", weibullModulusSetting, 0.0);
    settings.registerDoubleSetting("strength_scatter_seed", scatterSeedSetting, 0.0);
    if (strengthSource == STRENGTH_FROM_SOIL_PROPERTIES) {
      settings.registerOnOff("tension_cutoff", tensionCutoff, true);
      settings.registerOnOff("mohr_coulomb", mohrCoulomb, false);
    }
  }

  // The strength factor gets its history value only with scatter on: off stores and moves nothing.
  void postSettings(IContactHistorySetup *hsetup, ContactModelBase *cmb)
  {
    if (isWall) return;
    if (scatterCovSetting != 0.0 && weibullModulusSetting != 0.0)
      failSetting("strength_scatter_cov and strength_weibull_modulus exclude each other: give one");
    scatter.distribution = scatterCovSetting != 0.0 ? soilbond::StrengthScatter::Normal
                           : weibullModulusSetting != 0.0 ? soilbond::StrengthScatter::Weibull
                                                          : soilbond::StrengthScatter::None;
    scatter.coefficientOfVariation = scatterCovSetting;
    scatter.weibullModulus = weibullModulusSetting;
    const bool integralSeed = scatterSeedSetting >= 1.0 && scatterSeedSetting <= 2147483647.0 &&
                              scatterSeedSetting == std::floor(scatterSeedSetting);
    scatter.seed = integralSeed ? static_cast<long>(scatterSeedSetting) : 0;
    const char *problem = soilbond::validateStrengthScatter(scatter);
    if (problem) failSetting(problem);
    if (scatter.distribution == soilbond::StrengthScatter::None) return;
    const int offset = hsetup->add_history_value("parallelBondStrengthFactor", "0");
    cmb->add_history_offset("parallel_bond_strength_factor", offset);
    strengthFactorSlot = offset - historyOffset;
  }

  void connectToProperties(PropertyRegistry &registry)
  {
    if (isWall) return;
    // A ghost image carries its owner's position plus a box length, rounded: two ranks would not
    // agree bit for bit on a bond across the boundary, so they could break it on different steps.
    if (domain->xperiodic || domain->yperiodic || domain->zperiodic) {
      char message[256];
      snprintf(message, sizeof(message),
               "%s does not support periodic boundaries (a bond across one would not be computed "
               "alike on every MPI rank): use 'boundary f f f' or walls", modelName);
      error->all(FLERR, message);
    }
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
    registerReach();
    checkTimeStep();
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
    dormantGroupBit = bondFix ? bondFix->dormantBondGroupBit() : 0;
    if (bondFix) bondFix->beginForcePass(&parameters[0], ntypes);
    pendingBonds.clear();
    applyForces = sidata.computeflag;
    // LIGGGHTS calls the model only for pairs closer than contact_distance_factor (r_i + r_j), and
    // keeps their history at a rebuild only there: an intact bond must stay well inside.
    const double reach = 1.0 + kReachGuardFraction * (neighbor->contactDistanceFactor - 1.0);
    reachGuardSq = reach * reach;
    // Setup passes (shearupdate 0) recompute loads without advancing the bond.
    stepTime = sidata.shearupdate ? update->dt : 0.0;
  }

  // The pair loop only collected the intact bonds; they are advanced here, one after another
  // in a tight loop, so that the processor overlaps the long chain of one bond (square root,
  // divisions) with the next one's instead of waiting for it inside LIGGGHTS' pair loop.
  void endPass(SurfacesIntersectData &, ForceData &, ForceData &)
  {
    if (isWall || pendingBonds.empty()) return;
    if (strengthFactorSlot >= 0)
      advancePendingBondsWithScatter<true>();
    else
      advancePendingBondsWithScatter<false>();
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
  // An intact bond met in the pair loop, advanced in endPass. A is the lower-tag atom.
  struct PendingBond {
    double *history;
    int *contactFlags;
    int a, b;  // local or ghost indices
    int itype, jtype;
  };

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

  void failSetting(const char *problem)
  {
    char message[512];
    snprintf(message, sizeof(message), "%s: %s", modelName, problem);
    error->all(FLERR, message);
  }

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

  // Stops the run, or breaks the bond when asked to (break_at_reach on), before an intact bond
  // leaves the distance within which LIGGGHTS still calls the model for its pair.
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
    char message[512];
    snprintf(message, sizeof(message),
             "%s: the intact bond between atoms %d and %d is stretched to %.6g x (r_i + r_j), "
             "near the %.6g x the neighbour list keeps for it (contact_distance_factor %.6g): "
             "use 'neigh_modify contact_distance_factor %.3g' (a larger neighbor skin does not "
             "help), or the setting 'break_at_reach on' to break such bonds as mode reach",
             modelName, atom->tag[a], atom->tag[b], stretchRatio, std::sqrt(reachGuardSq),
             neighbor->contactDistanceFactor, 1.0 + 1.5 * (stretchRatio - 1.0) / kReachGuardFraction);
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

  // Widens LIGGGHTS' contact distance factor to the furthest an intact bond reaches: created at up
  // to (1 + G)(r_i + r_j), stretched until the axial stress alone breaks it (σ̄_c/k̄_n, times the
  // scatter's high strength factor), relative to the smallest pair, but never more than
  // kMaxStretchAllowance: a bond that still stretches further meets the run-time guard in
  // advancePendingBonds instead of widening every pair's reach.
  void registerReach()
  {
    double minRadius = 1e300;
    for (int i = 0; i < atom->nlocal; i++) minRadius = std::min(minRadius, atom->radius[i]);
    MPI_Allreduce(MPI_IN_PLACE, &minRadius, 1, MPI_DOUBLE, MPI_MIN, world);
    if (minRadius >= 1e300) return;  // no particles yet: registered again at the next run
    double stretchAllowance = 0.0;
    for (int a = 1; a <= ntypes; a++)
      for (int b = 1; b <= ntypes; b++)
        stretchAllowance = std::max(stretchAllowance, soilbond::maxIntactStretch(pairParameters(a, b)) /
                                                          (2.0 * minRadius));
    stretchAllowance *= soilbond::highStrengthFactor(scatter);
    if (stretchAllowance > kMaxStretchAllowance) stretchAllowance = kMaxStretchAllowance;
    const FixParallelBondCreate *fix = static_cast<FixParallelBondCreate *>(
        modify->find_fix_style("parallel_bond/create", 0));
    const double gap = fix ? fix->bondingGap() : 0.0;
    // 20 % margin: the guard sits at kReachGuardFraction of the widening, beyond any bond that
    // the kernel has not already broken in tension.
    neighbor->register_contact_dist_factor(1.0 + 1.2 * (gap + stretchAllowance) + 1e-3);
  }

  // Critical time step over every particle's own bonded twin (same radius, mass, type pair
  // properties): no bonded pair vibrates faster than the fastest twin (src_extension/README.md,
  // "Critical time step"), so the smallest twin step bounds them all.
  void checkTimeStep()
  {
    double criticalStep = 1e300;
    int criticalType = 0;
    double criticalRadius = 0.0, criticalMass = 0.0;
    // The contact springs per type pair, looked up once: each lookup searches the fixes by name.
    std::vector<double> normalSpring((ntypes + 1) * (ntypes + 1)), shearSpring(normalSpring.size());
    for (int a = 1; a <= ntypes; a++)
      for (int b = 1; b <= ntypes; b++) {
        normalSpring[a * (ntypes + 1) + b] = contactStiffness("kn", a, b);
        shearSpring[a * (ntypes + 1) + b] = contactStiffness("kt", a, b);
      }
    const int *type = atom->type;
    for (int i = 0; i < atom->nlocal; i++) {
      const double radius = atom->radius[i], mass = atom->rmass[i];
      const double inertia = 0.4 * mass * radius * radius;
      const soilbond::BondedPairInertia twin = {mass, mass, inertia, inertia, radius, radius};
      for (int b = 1; b <= ntypes; b++) {
        const int pair = type[i] * (ntypes + 1) + b;
        const double step = soilbond::bondCriticalTimeSteps(twin, normalSpring[pair], shearSpring[pair],
                                                             parameters[pair]).critical;
        if (step < criticalStep) {
          criticalStep = step;
          criticalType = type[i];
          criticalRadius = radius;
          criticalMass = mass;
        }
      }
    }
    struct {
      double value;
      int rank;
    } local = {criticalStep, comm->me}, global;
    MPI_Allreduce(&local, &global, 1, MPI_DOUBLE_INT, MPI_MINLOC, world);
    if (global.value >= 1e300) return;  // no particles yet: checked again at the next run
    double where[3] = {static_cast<double>(criticalType), criticalRadius, criticalMass};
    MPI_Bcast(where, 3, MPI_DOUBLE, global.rank, world);
    if (update->dt <= global.value) return;
    char message[512];
    snprintf(message, sizeof(message),
             "%s: time step %g s is above the critical time step of the bonded particles, %g s "
             "(particle of type %d, radius %g m, mass %g kg; bond and contact springs in "
             "translation, bond springs in rotation)",
             modelName, update->dt, global.value, static_cast<int>(where[0]), where[1], where[2]);
    if (criticalTimeStepError)
      error->all(FLERR, message);
    else if (comm->me == 0)
      error->warning(FLERR, message);
  }

  // Called for every pair LIGGGHTS finds within the contact distance: notes the intact bonds (and
  // creates the new ones) for endPass.
  void updateBond(SurfacesCloseData &data, ForceData &, ForceData &)
  {
    if (isWall) return;
    double *history = data.contact_history + historyOffset;
    const double status = history[soilbond::kHistoryStatus];
    if (status != static_cast<double>(soilbond::BondStatus::Intact)) {
      if (status == static_cast<double>(soilbond::BondStatus::Broken)) return;
      if (!creating && !dormantGroupBit) return;
      if (!createsBond(data)) return;
      createBondAt(data, history);
    }
    const int *tag = atom->tag;
    // The lower tag is A on every rank, so ranks sharing a bond agree bit for bit.
    const bool iIsA = tag[data.i] < tag[data.j];
    const PendingBond pending = {history, data.contact_flags, iIsA ? data.i : data.j,
                                 iIsA ? data.j : data.i, data.itype, data.jtype};
    pendingBonds.push_back(pending);
    // Keeps the pair's history through neighbour-list rebuilds.
    if (data.contact_flags) *data.contact_flags |= CONTACT_COHESION_MODEL;
  }

  void createBondAt(const SurfacesCloseData &data, double *history)
  {
    const int *tag = atom->tag;
    const int a = tag[data.i] < tag[data.j] ? data.i : data.j;
    const int b = a == data.i ? data.j : data.i;
    soilbond::createBond(kinematics(a), kinematics(b)).toHistory(history);
    // A pure function of the IDs: the same on every rank, and again for a restored dormant bond.
    if (strengthFactorSlot >= 0)
      history[strengthFactorSlot] = soilbond::bondStrengthFactor(scatter, tag[a], tag[b]);
    if (creating && a < atom->nlocal) bondFix->recordCreatedBond();
  }

  soilbond::ParticleKinematics kinematics(int i) const
  {
    const soilbond::ParticleKinematics k = {atom->x[i], atom->v[i], atom->omega[i], atom->radius[i]};
    return k;
  }

  template <bool kScatter>
  void advancePendingBondsWithScatter()
  {
    if (bending)
      twisting ? advancePendingBonds<true, true, kScatter>() : advancePendingBonds<true, false, kScatter>();
    else
      twisting ? advancePendingBonds<false, true, kScatter>() : advancePendingBonds<false, false, kScatter>();
  }

  // The intact bonds in batches: gathered into the kernel's structure of arrays, advanced in SIMD
  // lanes, then stored and applied one by one; breaks, non-finite input and the reach guard take
  // the one-bond path.
  template <bool kBending, bool kTwisting, bool kScatter>
  void advancePendingBonds()
  {
    PairGran *pair = static_cast<PairGran *>(force->pair);
    // Loop invariants in locals: the stores into double arrays below may alias double members.
    double **x = atom->x, **v = atom->v, **omega = atom->omega, *radius = atom->radius;
    double **f = atom->f, **torque = atom->torque;
    const int nlocal = atom->nlocal;
    const double dt = stepTime, guardSq = reachGuardSq;
    const int factorSlot = strengthFactorSlot;
    const soilbond::BondParameters *typePairs = &parameters[0];
    const int typeStride = ntypes + 1;
    const bool applying = applyForces, tallying = applyForces && pair->evflag;
    const size_t total = pendingBonds.size();
    for (size_t first = 0; first < total; first += soilbond::BondBatch::kCapacity) {
      const int count = static_cast<int>(std::min<size_t>(soilbond::BondBatch::kCapacity, total - first));
      const PendingBond *bonds = &pendingBonds[first];
      for (int lane = 0; lane < count; lane++) {
        const PendingBond &bond = bonds[lane];
        const int a = bond.a, b = bond.b;
        const soilbond::ParticleKinematics kinematicsA = {x[a], v[a], omega[a], radius[a]};
        const soilbond::ParticleKinematics kinematicsB = {x[b], v[b], omega[b], radius[b]};
        // Without scatter the constant 1: the kernel's strength products fold away.
        batch.setLane(lane, kinematicsA, kinematicsB, typePairs[bond.itype * typeStride + bond.jtype],
                      soilbond::BondState::fromHistory(bond.history), kScatter ? bond.history[factorSlot] : 1.0);
      }
      soilbond::advanceBondBatch<kBending, kTwisting>(batch, count, dt);
      for (int lane = 0; lane < count; lane++) {
        const PendingBond &bond = bonds[lane];
        const int a = bond.a, b = bond.b;
        const double radiusSum = radius[a] + radius[b];
        const bool beyondReach = batch.distanceSq(lane) > guardSq * radiusSum * radiusSum;
        if (!batch.holds(lane) || beyondReach) {
          finishBondInLane(lane, bond, kScatter ? bond.history[factorSlot] : 1.0, beyondReach);
          continue;
        }
        batch.storeIntactState(lane, bond.history);
        if (bondFix) bondFix->countIntactBond(a, b);
        if (!applying) continue;
        // newton off: each rank adds the pair's forces to its own atoms only.
        if (a < nlocal) {
          const double relax = pair->relax(a);
          for (int d = 0; d < 3; d++) {
            f[a][d] += relax * batch.forceOnA(lane, d);
            torque[a][d] += relax * batch.torqueOnA(lane, d);
          }
        }
        if (b < nlocal) {
          const double relax = pair->relax(b);
          for (int d = 0; d < 3; d++) {
            f[b][d] -= relax * batch.forceOnA(lane, d);
            torque[b][d] += relax * batch.torqueOnB(lane, d);
          }
        }
        if (tallying)
          pair->ev_tally_xyz(a, b, nlocal, 0, 0.0, 0.0, batch.forceOnA(lane, 0), batch.forceOnA(lane, 1),
                             batch.forceOnA(lane, 2), x[a][0] - x[b][0], x[a][1] - x[b][1], x[a][2] - x[b][2]);
      }
    }
  }

  // A lane whose bond did not simply hold: it broke, met the reach guard (beyondReach), or had
  // non-finite input. A bond the kernel broke in tension never meets the guard.
  SOILBOND_COLD void finishBondInLane(int lane, const PendingBond &bond, double strengthFactor, bool beyondReach)
  {
    const int a = bond.a, b = bond.b;
    const soilbond::ParticleKinematics kinematicsA = kinematics(a), kinematicsB = kinematics(b);
    const soilbond::BondParameters &params = pairParameters(bond.itype, bond.jtype);
    const soilbond::BondGeometry geometry =
        soilbond::makeBondGeometry(params.bondRadiusMultiplier, kinematicsA.radius, kinematicsB.radius);
    soilbond::BondState state = batch.state(lane);
    soilbond::BondLoads loads = batch.loads(lane);
    const bool holds = soilbond::bondHolds(state, params.strength, geometry, strengthFactor, batch.margins(lane), loads);
    if (loads.nonFinite) failNonFinite(kinematicsA, kinematicsB, a, b);
    if (holds && beyondReach)
      breakOrStopAtReach(batch.distanceSq(lane), kinematicsA.radius + kinematicsB.radius, geometry, state, loads,
                         a, b);
    // Broken here, by the kernel or at the reach: the other outcomes stopped the run above.
    state.toHistory(bond.history);
    if (bond.contactFlags) *bond.contactFlags &= ~CONTACT_COHESION_MODEL;
    if (a < atom->nlocal && bondFix) recordBreak(loads, kinematicsA, kinematicsB, a, b);
  }

  // A pair without bond state gets one in the bonding pass, or when both its atoms are among those
  // that have not moved since bonding (dormant bonds restored); either way only within the gap.
  bool createsBond(const SurfacesCloseData &data) const
  {
    if (!creating && !((atom->mask[data.i] & dormantGroupBit) && (atom->mask[data.j] & dormantGroupBit)))
      return false;
    if (!bondFix->bondable(data.i, data.j)) return false;
    const double gapLimit = (1.0 + bondFix->bondingGap()) * data.radsum;
    return data.rsq <= gapLimit * gapLimit;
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
    bondFix->recordBrokenBond(loads.breakMode, tagA, tagB, centre, loads.maxNormalStress,
                              loads.maxShearStress);
  }

  // Guard at 90 % of the widened reach; a stretch allowance of at most 25 % of r_i + r_j (the
  // fine soil's bonds stretch 15 % before they break in tension; "unbreakable" ones stay far less).
  static constexpr double kReachGuardFraction = 0.9;
  static constexpr double kMaxStretchAllowance = 0.25;

  const StrengthSource strengthSource;
  const char *modelName;
  const bool isWall;
  int historyOffset;
  bool bending, twisting;      // moment transmission (settings)
  bool criticalTimeStepError;  // off: a time step above critical only warns
  bool breakAtReach;           // on: a bond about to leave the reach breaks (mode reach), no error
  bool tensionCutoff, mohrCoulomb;  // strength rule of parallel_bond/soil
  double scatterCovSetting, weibullModulusSetting, scatterSeedSetting;  // settings as given
  soilbond::StrengthScatterParameters scatter;
  int strengthFactorSlot;  // of the strength factor, relative to the bond state; -1: no scatter
  int ntypes;
  std::vector<soilbond::BondParameters> parameters;  // per type pair
  std::vector<PendingBond> pendingBonds;
  soilbond::BondBatch batch;  // the lanes of advancePendingBonds
  bool applyForces;  // the pass adds forces (LIGGGHTS' computeflag)
  FixParallelBondCreate *bondFix;
  bool creating;
  int dormantGroupBit;  // atoms unmoved since bonding whose bonds are restored now (0: none)
  double reachGuardSq;  // (guard distance / (r_i + r_j))^2
  double stepTime;      // dt of this pass (s); 0 in setup passes
};

}  // namespace ContactModels
}  // namespace LIGGGHTS

#endif
