// SPDX-License-Identifier: GPL-2.0-or-later
#include "fix_parallel_bond_create.h"

#include <mpi.h>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_active_zone_mesh.h"
#include "force.h"
#include "input.h"
#include "modify.h"
#include "pair_gran.h"
#include "soil_arguments.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
const int kBrokenBondFields = 10;  // doubles per broken-bond record
// The broken-bond log is gathered to rank 0 this often (steps), at the end of a run and in a
// restart: a collective every step would cost more than the breaks.
const int kLogGatherInterval = 1000;
// Restart record: [kRestartVersion, counts..., creationDone, time]. Files written before the
// version marker start with the (non-negative) created count and have 7 counts.
const double kRestartVersion = -2.0;
const int kCountsBeforeVersion = 7;

double parseNumber(Error *error, const char *keyword, const char *text)
{
  double value = 0.0;
  if (!soilargs::readNumber(text, value)) {
    char message[256];
    snprintf(message, sizeof(message),
             "Illegal fix parallel_bond/create command: '%s' needs a number, got '%s'", keyword,
             text);
    error->all(FLERR, message);
  }
  return value;
}
}  // namespace

FixParallelBondCreate::FixParallelBondCreate(LAMMPS *lmp, int narg, char **arg)
  : Fix(lmp, narg, arg), gapFraction(0.0), creationDone(false), creationPass(false),
    logging(false), modelParameters(NULL), modelTypes(0), forcePasses(0),
    totalsPass(-1), logRowsKept(-1), restartTimeOffset(0.0), restartTime(-1.0),
    store(lmp), periodic(domain->xperiodic || domain->yperiodic || domain->zperiodic), deleteBonds(false),
    brokenBondLog(NULL)
{
  for (int iarg = 3; iarg < narg; iarg += 2) {
    if (iarg + 1 >= narg)
      error->all(FLERR, "Illegal fix parallel_bond/create command: keyword without value "
                        "(usage: fix ID group-ID parallel_bond/create [gap G] [log FILE])");
    if (strcmp(arg[iarg], "gap") == 0) {
      gapFraction = parseNumber(error, "gap", arg[iarg + 1]);
      if (!(gapFraction >= 0.0 && gapFraction < 1.0))
        error->all(FLERR, "Illegal fix parallel_bond/create command: gap must be in [0, 1) "
                          "(fraction of r_i + r_j)");
    } else if (strcmp(arg[iarg], "log") == 0) {
      logPath = arg[iarg + 1];
    } else {
      char message[256];
      snprintf(message, sizeof(message),
               "Illegal fix parallel_bond/create command: unknown keyword '%s' (valid: gap, log)",
               arg[iarg]);
      error->all(FLERR, message);
    }
  }

  std::fill(localCounts, localCounts + COUNT_SIZE, 0.0);
  std::fill(restartedCounts, restartedCounts + COUNT_SIZE, 0.0);

  vector_flag = 1;
  size_vector = COUNT_SIZE;
  global_freq = 1;
  extvector = 0;
  peratom_flag = 1;
  size_peratom_cols = 0;
  peratom_freq = 1;
  restart_global = 1;
  restart_peratom = 1;
  // A periodic box sends every ghost's owner coordinates each step; any other sends nothing.
  comm_forward = periodic ? 3 : 0;

  grow_arrays(atom->nmax);
  atom->add_callback(0);
  atom->add_callback(1);

  // Opened at the first init(): read_restart's state (restart()) arrives after the constructor.
  logging = !logPath.empty();
}

FixParallelBondCreate::~FixParallelBondCreate()
{
  atom->delete_callback(id, 0);
  atom->delete_callback(id, 1);
  if (brokenBondLog) fclose(brokenBondLog);
}

int FixParallelBondCreate::setmask()
{
  return PRE_EXCHANGE | POST_INTEGRATE | PRE_FORCE | END_OF_STEP;
}

void FixParallelBondCreate::init()
{
  PairGran *pair = static_cast<PairGran *>(force->pair_match("gran", 0));
  if (!pair || !(pair->contact_match("cohesion", "parallel_bond") ||
                 pair->contact_match("cohesion", "parallel_bond/soil"))) {
    // A pair style replaced while the fix holds bonds: they would carry no load.
    const double intact = globalCounts()[INTACT];
    if (intact > 0.0) {
      char message[512];
      snprintf(message, sizeof(message),
               "fix %s parallel_bond/create holds %.0f intact bonds, which the pair style does not "
               "compute: define pair_style gran with 'cohesion parallel_bond' or "
               "'cohesion parallel_bond/soil' again to keep them, or delete them with "
               "'fix_modify %s delete_bonds yes' and 'unfix %s'",
               id, intact, id, id);
      error->all(FLERR, message);
    }
    error->all(FLERR, "fix parallel_bond/create needs pair_style gran with "
                      "'cohesion parallel_bond' or 'cohesion parallel_bond/soil'");
  }
  if (modify->n_fixes_style("parallel_bond/create") > 1)
    error->all(FLERR, "Only one fix parallel_bond/create may be defined");
  // A bond finds its partner atom by ID: the array map, as 'atom_modify map array' would set it
  // (a restart file does not keep the map style).
  if (!atom->map_style) {
    atom->map_style = 1;
    atom->map_init();
    atom->map_set();
  }
  // Looked up every run: the zone may be defined or removed between runs.
  const FixActiveZoneMesh *zone =
      static_cast<FixActiveZoneMesh *>(modify->find_fix_style("active_zone/mesh", 0));
  store.setRestingGroupBit(zone ? zone->frozenGroupBit() : 0);
  if (logging && comm->me == 0 && !brokenBondLog) openBrokenBondLog();
}

// A run continued from a restart file keeps the rows the log held when that file was written
// (its broken count: write_restart writes the log first) and drops those a run that went on
// wrote after it, so the log reads as that of one uninterrupted run. Otherwise a new log.
void FixParallelBondCreate::openBrokenBondLog()
{
  std::vector<std::string> kept;
  if (logRowsKept > 0) {
    if (FILE *previous = fopen(logPath.c_str(), "r")) {
      std::string line;
      long rows = -1;  // the header line comes first
      int c;
      while (rows < logRowsKept && (c = fgetc(previous)) != EOF) {
        line += static_cast<char>(c);
        if (c != '\n') continue;
        if (rows >= 0) kept.push_back(line);
        rows++;
        line.clear();
      }
      fclose(previous);
    }
    if (static_cast<long>(kept.size()) < logRowsKept) {
      char message[512];
      snprintf(message, sizeof(message),
               "fix parallel_bond/create: log file %s holds %ld of the %ld breaks before the "
               "restart; the log continues without the others",
               logPath.c_str(), static_cast<long>(kept.size()), logRowsKept);
      error->warning(FLERR, message);
    }
  }
  brokenBondLog = fopen(logPath.c_str(), "w");
  if (!brokenBondLog) {
    char message[512];
    snprintf(message, sizeof(message), "fix parallel_bond/create: cannot open log file %s",
             logPath.c_str());
    error->one(FLERR, message);
  }
  fprintf(brokenBondLog, "step,time_s,atomA,atomB,x_m,y_m,z_m,mode,sigma_max_Pa,tau_max_Pa\n");
  for (size_t k = 0; k < kept.size(); k++) fputs(kept[k].c_str(), brokenBondLog);
  fflush(brokenBondLog);
}

void FixParallelBondCreate::setup_pre_force(int)
{
  shareOwnerPositions();
  creationPass = !creationDone;
  // Only now do step and time step have their values for the run.
  if (restartTime >= 0.0) {
    restartTimeOffset = restartTime - update->get_cur_time();
    restartTime = -1.0;
  }
}

void FixParallelBondCreate::pre_force(int)
{
  shareOwnerPositions();
}

// Periodic box only: every atom's owner coordinates, a ghost's sent unshifted from its owner
// (LIGGGHTS' ghost image carries them plus a box length, rounded), for periodicBondEnds.
void FixParallelBondCreate::shareOwnerPositions()
{
  if (!periodic) return;
  double **x = atom->x;
  for (int i = 0; i < atom->nlocal; i++) std::copy(x[i], x[i] + 3, &ownerPositions[3 * static_cast<size_t>(i)]);
  comm->forward_comm_fix(this);
}

int FixParallelBondCreate::pack_comm(int n, int *list, double *buffer, int, int *)
{
  for (int k = 0; k < n; k++) std::copy(&ownerPositions[3 * static_cast<size_t>(list[k])],
                                        &ownerPositions[3 * static_cast<size_t>(list[k])] + 3, buffer + 3 * k);
  return 3;  // values per atom, as LIGGGHTS' forward_comm_fix counts them
}

void FixParallelBondCreate::unpack_comm(int n, int first, double *buffer)
{
  std::copy(buffer, buffer + 3 * n, &ownerPositions[3 * static_cast<size_t>(first)]);
}

// The bonds' newest state goes into their atoms' records before atoms change rank or index.
void FixParallelBondCreate::setup_pre_exchange()
{
  pre_exchange();
}

void FixParallelBondCreate::pre_exchange()
{
  store.storeListInRecords();
  comm->maxexchange_fix = std::max(comm->maxexchange_fix, store.largestPackedSize() + 1);
}

void FixParallelBondCreate::setup(int)
{
  if (creationPass) creationDone = true;
  creationPass = false;
  writeBrokenBondLog();
}

void FixParallelBondCreate::post_integrate()
{
  checkFiniteMotion();
}

void FixParallelBondCreate::end_of_step()
{
  if (update->ntimestep % kLogGatherInterval == 0) writeBrokenBondLog();
}

// A non-finite force from any fix (post_force, after the bonds) makes the position non-finite
// in the next initial_integrate, and the atom would be dropped at the neighbour-list build that
// follows, before its bonds could see it: so check between the two. Positions only, one sum per
// atom: a NaN or infinite velocity or force has reached them by now, and a spin reaches the bond
// kernel, which checks it itself. Costs a few additions per atom and step.
void FixParallelBondCreate::checkFiniteMotion() const
{
  double **x = atom->x;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    if (std::isfinite(x[i][0] + x[i][1] + x[i][2]) || !(mask[i] & groupbit)) continue;
    char message[512];
    snprintf(message, sizeof(message),
             "fix parallel_bond/create: non-finite position of atom %d at step " BIGINT_FORMAT
             " (a NaN or infinite velocity or force moved it): the run is unstable (time step, "
             "stiffness, or a force or input that produced NaN or inf)",
             atom->tag[i], update->ntimestep);
    error->one(FLERR, message);
  }
}

void FixParallelBondCreate::post_run()
{
  // Between runs commands may delete or reorder atoms.
  store.storeListInRecords();
  writeBrokenBondLog();
}

// unfix, or the fix defined again with its ID (LIGGGHTS deletes the old one): the records of
// the intact bonds would go with it. Both are input commands, run by every rank alike.
void FixParallelBondCreate::pre_delete(bool unfixflag)
{
  if (!unfixflag) return;  // the end of the input or 'clear'
  const double intact = globalCounts()[INTACT];
  if (intact <= 0.0) return;
  // 'unfix ID' has one argument, 'fix ID group style ...' at least three.
  const bool unfixing = input->narg < 3;
  char message[512];
  if (deleteBonds) {
    snprintf(message, sizeof(message), "%s %s deletes %.0f intact bonds (fix_modify %s delete_bonds yes)",
             unfixing ? "unfix" : "defining again fix", id, intact, id);
    if (comm->me == 0) error->warning(FLERR, message);
    return;
  }
  if (unfixing)
    snprintf(message, sizeof(message),
             "unfix %s deletes %.0f intact bonds: keep the fix defined to keep them (it bonds only "
             "once, at the first run), or give 'fix_modify %s delete_bonds yes' first to delete them",
             id, intact, id);
  else
    snprintf(message, sizeof(message),
             "fix %s parallel_bond/create defined again deletes its %.0f intact bonds (the new fix "
             "bonds anew at the next run): keep the first definition to keep them, or give "
             "'fix_modify %s delete_bonds yes' first to delete them",
             id, intact, id);
  error->all(FLERR, message);
}

int FixParallelBondCreate::modify_param(int narg, char **arg)
{
  if (strcmp(arg[0], "delete_bonds") != 0) return 0;
  if (narg < 2 || (strcmp(arg[1], "yes") != 0 && strcmp(arg[1], "no") != 0))
    error->all(FLERR, "Illegal fix_modify command: delete_bonds needs yes or no");
  deleteBonds = strcmp(arg[1], "yes") == 0;
  return 2;
}

bool FixParallelBondCreate::bondable(int i, int j) const
{
  const int *mask = atom->mask;
  return (mask[i] & groupbit) && (mask[j] & groupbit);
}

void FixParallelBondCreate::beginForcePass(const soilbond::BondParameters *parameters, int ntypes)
{
  modelParameters = parameters;
  modelTypes = ntypes;
  forcePasses++;
}

const soilbond::BondParameters &FixParallelBondCreate::bondParameters(int itype, int jtype) const
{
  if (!modelParameters || itype < 1 || jtype < 1 || itype > modelTypes || jtype > modelTypes)
    error->one(FLERR, "fix parallel_bond/create: bond parameters asked for before the first "
                      "force computation, or for an atom type outside 1..ntypes");
  return modelParameters[itype * (modelTypes + 1) + jtype];
}

void FixParallelBondCreate::recordBrokenBond(soilbond::BreakMode mode, int tagA, int tagB,
                                             const double *centre, double maxNormalStress,
                                             double maxShearStress)
{
  localCounts[BROKEN] += 1.0;
  switch (mode) {
    case soilbond::BreakMode::Tension: localCounts[BROKEN_TENSION] += 1.0; break;
    case soilbond::BreakMode::Shear: localCounts[BROKEN_SHEAR] += 1.0; break;
    case soilbond::BreakMode::Bending: localCounts[BROKEN_BENDING] += 1.0; break;
    case soilbond::BreakMode::Twist: localCounts[BROKEN_TWIST] += 1.0; break;
    case soilbond::BreakMode::Reach: localCounts[BROKEN_REACH] += 1.0; break;
    case soilbond::BreakMode::None: break;
  }
  if (!logging) return;
  BrokenBond record = {static_cast<double>(update->ntimestep), currentTime(),
                       static_cast<double>(tagA), static_cast<double>(tagB),
                       {centre[0], centre[1], centre[2]}, static_cast<double>(mode),
                       maxNormalStress, maxShearStress};
  brokenBonds.push_back(record);
}

double FixParallelBondCreate::currentTime() const
{
  return update->get_cur_time() + restartTimeOffset;
}

// restartedCounts are non-zero on rank 0 only, so they enter the sum once and
// every rank gets the same totals. Counts change only in force computations, which
// every rank runs alike, so one reduction serves all columns read after a pass.
const double *FixParallelBondCreate::globalCounts()
{
  if (totalsPass == forcePasses) return totals;
  double local[COUNT_SIZE];
  for (int k = 0; k < COUNT_SIZE; k++) local[k] = localCounts[k] + restartedCounts[k];
  MPI_Allreduce(local, totals, COUNT_SIZE, MPI_DOUBLE, MPI_SUM, world);
  totals[INTACT] = totals[CREATED] - totals[BROKEN];
  totalsPass = forcePasses;
  return totals;
}

double FixParallelBondCreate::compute_vector(int n)
{
  return globalCounts()[n];
}

// Gathers every rank's breaks on rank 0 and writes them sorted by (step, atomA,
// atomB), so the log is the same whatever the number of ranks.
void FixParallelBondCreate::writeBrokenBondLog()
{
  static_assert(sizeof(BrokenBond) == kBrokenBondFields * sizeof(double),
                "a BrokenBond is gathered as kBrokenBondFields plain doubles");
  if (!logging) return;
  int localCount = static_cast<int>(brokenBonds.size());
  int anyBroken = 0;
  MPI_Allreduce(&localCount, &anyBroken, 1, MPI_INT, MPI_MAX, world);
  if (!anyBroken) return;

  const int nprocs = comm->nprocs;
  std::vector<int> counts(nprocs), displacements(nprocs);
  const int localDoubles = localCount * kBrokenBondFields;
  MPI_Gather(&localDoubles, 1, MPI_INT, &counts[0], 1, MPI_INT, 0, world);
  int total = 0;
  for (int p = 0; p < nprocs; p++) {
    displacements[p] = total;
    total += counts[p];
  }
  std::vector<BrokenBond> all(comm->me == 0 ? total / kBrokenBondFields : 0);
  // A BrokenBond is kBrokenBondFields plain doubles.
  MPI_Gatherv(localCount ? reinterpret_cast<double *>(&brokenBonds[0]) : NULL, localDoubles,
              MPI_DOUBLE, all.empty() ? NULL : reinterpret_cast<double *>(&all[0]), &counts[0],
              &displacements[0], MPI_DOUBLE, 0, world);
  brokenBonds.clear();
  if (comm->me != 0 || !brokenBondLog) return;

  std::sort(all.begin(), all.end(), [](const BrokenBond &a, const BrokenBond &b) {
    if (a.step != b.step) return a.step < b.step;
    if (a.tagA != b.tagA) return a.tagA < b.tagA;
    return a.tagB < b.tagB;
  });
  for (size_t k = 0; k < all.size(); k++) {
    const BrokenBond &r = all[k];
    fprintf(brokenBondLog, "%.0f,%.10g,%.0f,%.0f,%.10g,%.10g,%.10g,%s,%.10g,%.10g\n", r.step,
            r.time, r.tagA, r.tagB, r.centre[0], r.centre[1], r.centre[2],
            soilbond::breakModeName(static_cast<soilbond::BreakMode>(static_cast<int>(r.mode))),
            r.maxNormalStress, r.maxShearStress);
  }
  fflush(brokenBondLog);
}

void FixParallelBondCreate::write_restart(FILE *fp)
{
  // Breaks logged so far belong to the file's past: a continued run must not repeat them.
  writeBrokenBondLog();
  const double *counts = globalCounts();
  if (comm->me != 0) return;
  double state[COUNT_SIZE + 3];
  state[0] = kRestartVersion;
  std::copy(counts, counts + COUNT_SIZE, state + 1);
  state[COUNT_SIZE + 1] = creationDone ? 1.0 : 0.0;
  // The file's step is update->ntimestep again when it is read back.
  state[COUNT_SIZE + 2] = currentTime();
  const int size = static_cast<int>(sizeof(state));
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(state, sizeof(state), 1, fp);
}

void FixParallelBondCreate::restart(char *buffer)
{
  const double *state = reinterpret_cast<const double *>(buffer);
  const bool versioned = state[0] == kRestartVersion;
  const int counts = versioned ? static_cast<int>(COUNT_SIZE) : kCountsBeforeVersion;
  if (versioned) state++;
  // Totals live on rank 0 only, so that the sum over ranks counts them once.
  std::fill(restartedCounts, restartedCounts + COUNT_SIZE, 0.0);
  for (int k = 0; k < counts; k++) restartedCounts[k] = comm->me == 0 ? state[k] : 0.0;
  creationDone = state[counts] != 0.0;
  restartTime = state[counts + 1];
  logRowsKept = static_cast<long>(state[BROKEN]);
}

void FixParallelBondCreate::grow_arrays(int nmax)
{
  store.grow(nmax);
  if (periodic) ownerPositions.resize(3 * static_cast<size_t>(nmax));
  vector_atom = store.intactBondCounts();
}

void FixParallelBondCreate::copy_arrays(int i, int j, int)
{
  store.copy(i, j);
}

int FixParallelBondCreate::pack_exchange(int i, double *buffer)
{
  return store.pack(i, buffer);
}

int FixParallelBondCreate::unpack_exchange(int nlocal, double *buffer)
{
  return store.unpack(nlocal, buffer);
}

// LAMMPS' per-atom restart layout: each fix's values are led by their count, itself included.
int FixParallelBondCreate::pack_restart(int i, double *buffer)
{
  store.storeListInRecords();
  buffer[0] = store.packedSize(i) + 1;
  return store.pack(i, buffer + 1) + 1;
}

void FixParallelBondCreate::unpack_restart(int nlocal, int nth)
{
  const double *values = atom->extra[nlocal];
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(values[m]);
  store.unpack(nlocal, values + m + 1);
}

// LIGGGHTS sizes every atom's restart data before it packs them (and writes the sizes into the
// file): broken bonds' records are dropped first, so both see the same records. A restart file
// written in a run (the restart command) meets bonds broken since the last neighbour build.
int FixParallelBondCreate::size_restart(int i)
{
  store.storeListInRecords();
  return store.packedSize(i) + 1;
}

// Called on every rank while the file is written; the file keeps rank 0's value, which must hold
// any atom's records.
int FixParallelBondCreate::maxsize_restart()
{
  store.storeListInRecords();
  int local = store.largestPackedSize() + 1, global = 0;
  MPI_Allreduce(&local, &global, 1, MPI_INT, MPI_MAX, world);
  return global;
}

double FixParallelBondCreate::memory_usage()
{
  return store.memoryUsage() + ownerPositions.capacity() * sizeof(double);
}
