// SPDX-License-Identifier: GPL-2.0-or-later
// The part of the parallel-bond adapter that runs when a run is set up: the model's settings, its
// per-type-pair properties (fix property/global, connectToProperties) and their checks, the bonds'
// reach (the ghost cutoff) and the critical time step. The force pass that advances the bonds is
// ParallelBondCohesion (parallel_bond_contact.h), which derives from this.
#ifndef SOIL_PARALLEL_BOND_CONTACT_SETUP_H
#define SOIL_PARALLEL_BOND_CONTACT_SETUP_H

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
#include "fix_property_global.h"
#include "global_properties.h"
#include "modify.h"
#include "neighbor.h"
#include "parallel_bond_critical_step.h"
#include "parallel_bond_kernel.h"
#include "parallel_bond_soil_rules.h"
#include "parallel_bond_strength_scatter.h"
#include "update.h"

namespace LIGGGHTS {
namespace ContactModels {

class ParallelBondSetup : public CohesionModelBase {
 public:
  enum StrengthSource { STRENGTH_FROM_BOND_PROPERTIES, STRENGTH_FROM_SOIL_PROPERTIES };

  ParallelBondSetup(LAMMPS *lmp, IContactHistorySetup *hsetup, ContactModelBase *cmb,
                    StrengthSource source, const char *modelName)
    : CohesionModelBase(lmp, hsetup, cmb), strengthSource(source), modelName(modelName),
      isWall(cmb->is_wall()), bending(true), twisting(true),
      criticalTimeStepError(true), breakAtReach(false), tensionCutoff(true), mohrCoulomb(false),
      scatterCovSetting(0.0), weibullModulusSetting(0.0), scatterSeedSetting(0.0),
      scatter(soilbond::StrengthScatterParameters()),
      ntypes(0), bondReach(1.0), maxRadius(0.0), reachGuardSq(0.0), strengthFactorsChecked(false)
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

 protected:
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
  double bondReach;     // furthest an intact bond reaches, over r_i + r_j (-)
  double maxRadius;     // of the largest particle (m)
  double reachGuardSq;  // (guard distance / (r_i + r_j))^2
  bool strengthFactorsChecked;  // in this run
};

}  // namespace ContactModels
}  // namespace LIGGGHTS

#endif
