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
      isWall(cmb->is_wall()), bending(true), twisting(true),
      criticalTimeStepError(true), breakAtReach(false), tensionCutoff(true), mohrCoulomb(false),
      scatterCovSetting(0.0), weibullModulusSetting(0.0), scatterSeedSetting(0.0),
      scatter(soilbond::StrengthScatterParameters()),
      ntypes(0), applyForces(true), bondFix(NULL), creating(false), bondReach(1.0), maxRadius(0.0), reachGuardSq(0.0),
      strengthFactorsChecked(false),
      stepTime(0.0)
  {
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

  void postSettings(IContactHistorySetup *, ContactModelBase *)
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
  }

  void connectToProperties(PropertyRegistry &registry)
  {
    if (isWall) return;
    if (domain->triclinic && (domain->xperiodic || domain->yperiodic || domain->zperiodic)) {
      char message[256];
      snprintf(message, sizeof(message), "%s: bonds across the boundaries of a periodic triclinic box are "
               "not supported: use an orthogonal box", modelName);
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
    strengthFactorsChecked = false;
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

  // The furthest an intact bond reaches, relative to r_i + r_j: created at up to (1 + G)(r_i + r_j),
  // stretched until the axial stress alone breaks it (σ̄_c/k̄_n, times the scatter's high strength
  // factor), relative to the smallest pair, but never more than kMaxStretchAllowance: a bond that
  // still stretches further meets the run-time guard in advanceBonds. A bond's partner must be a
  // ghost on every rank that owns the other atom, so the ghost cutoff is raised to the reach of
  // the largest pair; the pairs' contact distance is widened only for the bonding pass.
  void registerReach()
  {
    double radiusRange[2] = {1e300, 1e300};  // smallest radius, minus the largest
    for (int i = 0; i < atom->nlocal; i++) {
      radiusRange[0] = std::min(radiusRange[0], atom->radius[i]);
      radiusRange[1] = std::min(radiusRange[1], -atom->radius[i]);
    }
    MPI_Allreduce(MPI_IN_PLACE, radiusRange, 2, MPI_DOUBLE, MPI_MIN, world);
    if (radiusRange[0] >= 1e300) return;  // no particles yet: registered again at the next run
    const double minRadius = radiusRange[0];
    maxRadius = -radiusRange[1];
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
    // LIGGGHTS calls the model only for pairs closer than contact_distance_factor (r_i + r_j).
    if (fix && fix->bondsToCreate()) neighbor->register_contact_dist_factor(1.0 + gap + 1e-3);
    // 20 % margin: the guard sits at kReachGuardFraction of it, beyond any bond that the kernel
    // has not already broken in tension. A larger ghost cutoff given by the user lets bonds reach
    // further.
    bondReach = 1.0 + 1.2 * (gap + stretchAllowance) + 1e-3;
    const double cutoff = bondReach * 2.0 * maxRadius + neighbor->skin;
    if (comm->cutghostuser < cutoff)
      comm->cutghostuser = cutoff;
    else
      bondReach = (comm->cutghostuser - neighbor->skin) / (2.0 * maxRadius);
    const double guard = 1.0 + kReachGuardFraction * (bondReach - 1.0);
    reachGuardSq = guard * guard;
    checkPeriodicLengths();
    if (comm->me == 0) {
      char message[256];
      snprintf(message, sizeof(message),
               "%s: bonds reach %.6g x (r_i + r_j), guarded at %.6g x; ghost cutoff %.6g m\n", modelName,
               bondReach, guard, comm->cutghostuser);
      if (screen) fputs(message, screen);
      if (logfile) fputs(message, logfile);
    }
  }

  // A bond across a periodic boundary is computed with the image of B nearest A: that image is
  // unique while every periodic box length exceeds twice the longest bond (the bonds' reach).
  void checkPeriodicLengths()
  {
    const int periodicity[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
    const double longest = bondReach * 2.0 * maxRadius;
    for (int d = 0; d < 3; d++) {
      if (!periodicity[d] || domain->prd[d] > 2.0 * longest) continue;
      char message[512];
      snprintf(message, sizeof(message),
               "%s: the periodic box length in %c, %g m, must exceed twice the bonds' reach, "
               "2 x %g m, so that a bond across the boundary has one nearest image: enlarge the box",
               modelName, "xyz"[d], domain->prd[d], longest);
      error->all(FLERR, message);
    }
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

  // Guard at 90 % of the bonds' reach; a stretch allowance of at most 25 % of r_i + r_j (the
  // fine soil's bonds stretch 15 % before they break in tension; "unbreakable" ones stay far less).
  static constexpr double kReachGuardFraction = 0.9;
  static constexpr double kMaxStretchAllowance = 0.25;

  const StrengthSource strengthSource;
  const char *modelName;
  const bool isWall;
  bool bending, twisting;      // moment transmission (settings)
  bool criticalTimeStepError;  // off: a time step above critical only warns
  bool breakAtReach;           // on: a bond about to leave the reach breaks (mode reach), no error
  bool tensionCutoff, mohrCoulomb;  // strength rule of parallel_bond/soil
  double scatterCovSetting, weibullModulusSetting, scatterSeedSetting;  // settings as given
  soilbond::StrengthScatterParameters scatter;
  int ntypes;
  std::vector<soilbond::BondParameters> parameters;  // per type pair
  soilbond::BondBatch batch;  // the lanes of advanceBonds
  bool applyForces;  // the pass adds forces (LIGGGHTS' computeflag)
  FixParallelBondCreate *bondFix;
  bool creating;
  double bondReach;     // furthest an intact bond reaches, over r_i + r_j (-)
  double maxRadius;     // of the largest particle (m)
  double reachGuardSq;  // (guard distance / (r_i + r_j))^2
  bool strengthFactorsChecked;  // in this run
  double stepTime;      // dt of this pass (s); 0 in setup passes
};

}  // namespace ContactModels
}  // namespace LIGGGHTS

#endif
