// SPDX-License-Identifier: GPL-2.0-or-later
#include "fix_parallel_bond_vtk.h"

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_parallel_bond_create.h"
#include "force.h"
#include "modify.h"
#include "pair_gran.h"
#include "parallel_bond_kernel.h"
#include "soil_arguments.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {

const char *const kUsage = "fix ID group-ID parallel_bond/vtk N file_prefix";

// The per-line values, in the order of the file's CellData arrays.
const char *const kCellArrays[] = {"normal_force_N", "shear_force_N", "sigma_ratio", "tau_ratio",
                                   "strength_factor"};
const int kCellArrayCount = 5;

FILE *openForWriting(Error *error, const std::string &path)
{
  FILE *file = fopen(path.c_str(), "w");
  if (!file) {
    char message[512];
    snprintf(message, sizeof(message),
             "fix parallel_bond/vtk: cannot open %s for writing (does its directory exist?)",
             path.c_str());
    error->one(FLERR, message);
  }
  return file;
}

// Directory-free name, for the references inside .pvtp and .pvd (relative to those files).
std::string baseName(const std::string &path)
{
  const std::string::size_type slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

FixParallelBondVtk::FixParallelBondVtk(LAMMPS *lmp, int narg, char **arg)
  : Fix(lmp, narg, arg), pair(NULL), bondFix(NULL), restartStep(0), restartTime(0.0),
    clockOffset(0.0), clockPending(false)
{
  if (narg != 5) {
    char message[256];
    snprintf(message, sizeof(message), "Illegal fix parallel_bond/vtk command: usage: %s", kUsage);
    error->all(FLERR, message);
  }
  long interval = 0;
  if (!soilargs::readInteger(arg[3], 1, 2147483647L, interval)) {
    char message[256];
    snprintf(message, sizeof(message),
             "Illegal fix parallel_bond/vtk command: N must be an integer >= 1 (steps between "
             "frames), got '%s'", arg[3]);
    error->all(FLERR, message);
  }
  nevery = static_cast<int>(interval);
  prefix = arg[4];
  // The frames so far go into restart files, so that a continued run's .pvd lists them too.
  restart_global = 1;
}

int FixParallelBondVtk::setmask()
{
  return END_OF_STEP;
}

void FixParallelBondVtk::init()
{
  pair = static_cast<PairGran *>(force->pair_match("gran", 0));
  bondFix = static_cast<FixParallelBondCreate *>(modify->find_fix_style("parallel_bond/create", 0));
  if (!pair || !bondFix)
    error->all(FLERR, "fix parallel_bond/vtk needs pair_style gran with 'cohesion parallel_bond' "
                      "or 'cohesion parallel_bond/soil', and fix parallel_bond/create");
  if (!(pair->contact_match("cohesion", "parallel_bond") ||
        pair->contact_match("cohesion", "parallel_bond/soil")))
    error->all(FLERR, "fix parallel_bond/vtk: the pair style has no parallel-bond cohesion model");
}

void FixParallelBondVtk::setup(int)
{
  if (clockPending) {  // the first run after read_restart: its clock against the recorded one
    clockOffset = restartTime - (update->atime + (restartStep - update->atimestep) * update->dt);
    clockPending = false;
  }

  // The bonds at the start of a run, unless the previous run ended on this frame.
  if (update->ntimestep % nevery == 0 &&
      (writtenSteps.empty() || writtenSteps.back() != static_cast<int>(update->ntimestep)))
    end_of_step();
}

void FixParallelBondVtk::end_of_step()
{
  std::vector<BondLine> lines;
  collectBonds(lines);
  writePiece(lines);
  writtenSteps.push_back(static_cast<int>(update->ntimestep));
  writtenTimes.push_back(simulatedTime());
  if (comm->me == 0) writeCollection();
}

// Restart record: the step and simulated time (s) of the write, the frame count, then each
// frame's step and time. LIGGGHTS starts the clock of a run continued from a restart file at
// zero; the frames' times go on from the recorded one.
void FixParallelBondVtk::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  std::vector<double> record;
  record.push_back(static_cast<double>(update->ntimestep));
  record.push_back(simulatedTime());
  record.push_back(static_cast<double>(writtenSteps.size()));
  for (size_t k = 0; k < writtenSteps.size(); k++) {
    record.push_back(writtenSteps[k]);
    record.push_back(writtenTimes[k]);
  }
  const int size = static_cast<int>(record.size() * sizeof(double));
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(&record[0], sizeof(double), record.size(), fp);
}

void FixParallelBondVtk::restart(char *buffer)
{
  const double *record = reinterpret_cast<const double *>(buffer);
  restartStep = static_cast<bigint>(record[0]);
  restartTime = record[1];
  clockPending = true;
  const size_t count = static_cast<size_t>(record[2]);
  writtenSteps.clear();
  writtenTimes.clear();
  for (size_t k = 0; k < count; k++) {
    writtenSteps.push_back(static_cast<int>(record[3 + 2 * k]));
    writtenTimes.push_back(record[4 + 2 * k]);
  }
}

double FixParallelBondVtk::simulatedTime() const
{
  return update->get_cur_time() + clockOffset;
}

// The bonds the step's force computation advanced. A bond between two ranks is listed on both:
// the rank owning the lower-ID atom writes it.
void FixParallelBondVtk::collectBonds(std::vector<BondLine> &lines)
{
  ParallelBondStore &store = bondFix->bondStore();
  const int nlocal = atom->nlocal;
  const int *tag = atom->tag;
  const int *type = atom->type;
  const int *mask = atom->mask;
  const double *radius = atom->radius;

  for (size_t k = 0; k < store.size(); k++) {
    const int a = store.atomA(k), b = store.atomB(k);
    if (!store.intact(k) || a >= nlocal || !(mask[a] & groupbit) || !(mask[b] & groupbit)) continue;
    const soilbond::BondState state = store.bondState(k);
    const soilbond::BondParameters &p = bondFix->bondParameters(type[a], type[b]);
    const soilbond::BondGeometry geometry =
        soilbond::makeBondGeometry(p.bondRadiusMultiplier, radius[a], radius[b]);
    const soilbond::RimStresses stress = soilbond::rimStresses(state, geometry);
    const double factor = store.strengthFactor(k);
    // Compression does not fail a bond (σ ratio 0); it raises the Mohr–Coulomb τ̄_c.
    const double shearStrength = factor * p.strength.bondShearStrength +
                                 std::max(0.0, -stress.axial) * p.strength.bondShearFriction;
    BondLine line;
    line.tagA = tag[a];
    line.tagB = tag[b];
    // In a periodic box B's image nearest A: a bond across the boundary is drawn across it.
    double ends[6];
    const double *pointA, *pointB;
    bondFix->bondEnds(a, b, ends, pointA, pointB);
    std::copy(pointA, pointA + 3, line.pointA);
    std::copy(pointB, pointB + 3, line.pointB);
    line.normalForce = -state.normalForce;
    line.shearForce = soilbond::norm(state.shearForce);
    line.sigmaRatio =
        std::max(0.0, stress.axial + stress.bending) / (factor * p.strength.bondNormalStrength);
    line.tauRatio = (stress.shear + stress.twist) / shearStrength;
    line.strengthFactor = factor;
    lines.push_back(line);
  }
}

std::string FixParallelBondVtk::piecePath(int step, int rank, bool withDirectory) const
{
  char suffix[64];
  if (rank < 0)
    snprintf(suffix, sizeof(suffix), "_%d.pvtp", step);
  else
    snprintf(suffix, sizeof(suffix), "_%d_%d.vtp", step, rank);
  const std::string path = prefix + suffix;
  return withDirectory ? path : baseName(path);
}

void FixParallelBondVtk::writePiece(const std::vector<BondLine> &lines) const
{
  const int step = static_cast<int>(update->ntimestep);
  FILE *file = openForWriting(error, piecePath(step, comm->me, true));
  const size_t n = lines.size();
  fprintf(file, "<?xml version=\"1.0\"?>\n"
                "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                "<PolyData>\n"
                "<Piece NumberOfPoints=\"%lu\" NumberOfVerts=\"0\" NumberOfLines=\"%lu\" "
                "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
          static_cast<unsigned long>(2 * n), static_cast<unsigned long>(n));
  fprintf(file, "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (size_t k = 0; k < n; k++) {
    const BondLine &l = lines[k];
    fprintf(file, "%.12g %.12g %.12g %.12g %.12g %.12g\n", l.pointA[0], l.pointA[1], l.pointA[2],
            l.pointB[0], l.pointB[1], l.pointB[2]);
  }
  fprintf(file, "</DataArray>\n</Points>\n<Lines>\n"
                "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
  for (size_t k = 0; k < n; k++)
    fprintf(file, "%lu %lu\n", static_cast<unsigned long>(2 * k),
            static_cast<unsigned long>(2 * k + 1));
  fprintf(file, "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
  for (size_t k = 0; k < n; k++) fprintf(file, "%lu\n", static_cast<unsigned long>(2 * k + 2));
  fprintf(file, "</DataArray>\n</Lines>\n<CellData Scalars=\"sigma_ratio\">\n");
  const char *idArrays[] = {"atomA", "atomB"};
  for (int c = 0; c < 2; c++) {
    fprintf(file, "<DataArray type=\"Int64\" Name=\"%s\" format=\"ascii\">\n", idArrays[c]);
    for (size_t k = 0; k < n; k++) fprintf(file, "%d\n", c == 0 ? lines[k].tagA : lines[k].tagB);
    fprintf(file, "</DataArray>\n");
  }
  for (int c = 0; c < kCellArrayCount; c++) {
    fprintf(file, "<DataArray type=\"Float64\" Name=\"%s\" format=\"ascii\">\n", kCellArrays[c]);
    for (size_t k = 0; k < n; k++) {
      const BondLine &l = lines[k];
      const double values[] = {l.normalForce, l.shearForce, l.sigmaRatio, l.tauRatio,
                               l.strengthFactor};
      fprintf(file, "%.12g\n", values[c]);
    }
    fprintf(file, "</DataArray>\n");
  }
  fprintf(file, "</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n");
  fclose(file);
}

// Rank 0: this frame's .pvtp over every rank's piece, and the .pvd time series of all frames.
void FixParallelBondVtk::writeCollection() const
{
  const int step = writtenSteps.back();
  FILE *file = openForWriting(error, piecePath(step, -1, true));
  fprintf(file, "<?xml version=\"1.0\"?>\n"
                "<VTKFile type=\"PPolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                "<PPolyData GhostLevel=\"0\">\n"
                "<PPoints>\n<PDataArray type=\"Float64\" NumberOfComponents=\"3\"/>\n</PPoints>\n"
                "<PCellData Scalars=\"sigma_ratio\">\n"
                "<PDataArray type=\"Int64\" Name=\"atomA\"/>\n<PDataArray type=\"Int64\" Name=\"atomB\"/>\n");
  for (int c = 0; c < kCellArrayCount; c++)
    fprintf(file, "<PDataArray type=\"Float64\" Name=\"%s\"/>\n", kCellArrays[c]);
  fprintf(file, "</PCellData>\n");
  for (int rank = 0; rank < comm->nprocs; rank++)
    fprintf(file, "<Piece Source=\"%s\"/>\n", piecePath(step, rank, false).c_str());
  fprintf(file, "</PPolyData>\n</VTKFile>\n");
  fclose(file);

  file = openForWriting(error, prefix + ".pvd");
  fprintf(file, "<?xml version=\"1.0\"?>\n"
                "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                "<Collection>\n");
  for (size_t k = 0; k < writtenSteps.size(); k++)
    fprintf(file, "<DataSet timestep=\"%.12g\" part=\"0\" file=\"%s\"/>\n", writtenTimes[k],
            piecePath(writtenSteps[k], -1, false).c_str());
  fprintf(file, "</Collection>\n</VTKFile>\n");
  fclose(file);
}
