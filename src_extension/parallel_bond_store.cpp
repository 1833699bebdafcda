// SPDX-License-Identifier: GPL-2.0-or-later
#include "parallel_bond_store.h"

#include <algorithm>
#include <cstdio>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "neighbor.h"

using namespace LAMMPS_NS;

ParallelBondStore::ParallelBondStore(LAMMPS *lmp)
  : Pointers(lmp), nmax(0), capacity(0), stride(0), restingGroupBit(0), listCurrent(false),
    listNeighbourBuild(-1)
{
}

void ParallelBondStore::grow(int newNmax)
{
  nmax = newNmax;
  records.resize(static_cast<size_t>(nmax) * stride);
  partnerTags.resize(static_cast<size_t>(nmax) * capacity);
  count.resize(nmax, 0);
  intactCount.resize(nmax, 0.0);
}

// Room for bondsPerAtom records on every atom of this rank: the rows are laid out again.
void ParallelBondStore::reserve(int bondsPerAtom)
{
  if (bondsPerAtom <= capacity) return;
  const int newCapacity = std::max(bondsPerAtom, capacity + capacity / 2);
  const size_t newStride = static_cast<size_t>(newCapacity) * kRecordSize;
  std::vector<double> laidOut(static_cast<size_t>(nmax) * newStride);
  std::vector<int> partnersLaidOut(static_cast<size_t>(nmax) * newCapacity);
  for (int i = 0; i < nmax; i++) {
    std::copy(records.begin() + i * stride, records.begin() + i * stride + count[i] * kRecordSize,
              laidOut.begin() + i * newStride);
    std::copy(partnerTags.begin() + static_cast<size_t>(i) * capacity,
              partnerTags.begin() + static_cast<size_t>(i) * capacity + count[i],
              partnersLaidOut.begin() + static_cast<size_t>(i) * newCapacity);
  }
  records.swap(laidOut);
  partnerTags.swap(partnersLaidOut);
  capacity = newCapacity;
  stride = newStride;
}

void ParallelBondStore::copy(int from, int to)
{
  std::copy(records.begin() + from * stride, records.begin() + from * stride + count[from] * kRecordSize,
            records.begin() + to * stride);
  std::copy(partnersOf(from), partnersOf(from) + count[from], partnersOf(to));
  count[to] = count[from];
  intactCount[to] = intactCount[from];
}

int ParallelBondStore::pack(int i, double *buffer)
{
  buffer[0] = count[i];
  std::copy(record(i, 0), record(i, 0) + count[i] * kRecordSize, buffer + 1);
  return packedSize(i);
}

int ParallelBondStore::unpack(int i, const double *buffer)
{
  const int n = static_cast<int>(buffer[0]);
  reserve(n);
  std::copy(buffer + 1, buffer + 1 + n * kRecordSize, record(i, 0));
  count[i] = n;
  copyPartnersFromRecords(i);
  intactCount[i] = n;
  return 1 + n * kRecordSize;
}

int ParallelBondStore::largestPackedSize() const
{
  int most = 0;
  for (int i = 0; i < atom->nlocal; i++) most = std::max(most, count[i]);
  return 1 + most * kRecordSize;
}

bool ParallelBondStore::holdsBond(int i, int partnerTag) const
{
  return findSlot(i, partnerTag) >= 0;
}

void ParallelBondStore::addBond(int i, int partnerTag, double strengthFactor, const soilbond::BondState &state)
{
  // The list's states go into the records first: the new record may lay the rows out again.
  storeListInRecords();
  reserve(count[i] + 1);
  double *r = record(i, count[i]);
  r[kPartner] = partnerTag;
  partnersOf(i)[count[i]] = partnerTag;
  r[kStrengthFactor] = strengthFactor;
  state.toHistory(r + kState);
  count[i]++;
  intactCount[i] += 1.0;
}

int ParallelBondStore::findSlot(int i, int partnerTag) const
{
  const int *partners = partnersOf(i);
  for (int s = 0; s < count[i]; s++)
    if (partners[s] == partnerTag) return s;
  return -1;
}

void ParallelBondStore::copyPartnersFromRecords(int i)
{
  for (int s = 0; s < count[i]; s++) partnersOf(i)[s] = static_cast<int>(record(i, s)[kPartner]);
}

int ParallelBondStore::slotOf(int i, int partnerTag)
{
  const int slot = findSlot(i, partnerTag);
  if (slot >= 0) return slot;
  char message[256];
  snprintf(message, sizeof(message),
           "fix parallel_bond/create: atom %d holds a bond with atom %d, which does not hold it",
           partnerTag, atom->tag[i]);
  error->one(FLERR, message);
  return -1;
}

// Frozen particles do not move: bonds between two of them keep their state and cost nothing.
bool ParallelBondStore::resting(int i, int j) const
{
  const int *mask = atom->mask;
  return (mask[i] & restingGroupBit) && (mask[j] & restingGroupBit);
}

void ParallelBondStore::prepareList()
{
  if (listCurrent && listNeighbourBuild == neighbor->ncalls) return;
  // Owned atoms keep their indices between neighbour builds, so the slots are still right.
  storeListInRecords();
  buildList();
}

// A bond between two owned atoms is listed once; one with a ghost is listed on each of the two
// ranks, which compute it alike (the kernel's A is the lower-ID atom on both) and so break it on the
// same step. The bonds come in the order of their owned atoms' indices (LIGGGHTS sorts atoms in
// space, so neighbouring bonds share atoms in the cache), partners found through the atom map.
void ParallelBondStore::buildList()
{
  atomAs.clear();
  atomBs.clear();
  slotAs.clear();
  slotBs.clear();
  strengthFactors.clear();
  listed.assign(static_cast<size_t>(atom->nlocal) * capacity, 0);
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++)
    for (int s = 0; s < count[i]; s++) {
      if (listed[static_cast<size_t>(i) * capacity + s]) continue;
      const int partnerTag = partnersOf(i)[s];
      const int j = atom->map(partnerTag);
      if (j < 0) {
        char message[512];
        snprintf(message, sizeof(message),
                 "fix parallel_bond/create: atom %d, bonded to atom %d, is neither owned by this "
                 "rank nor within its ghost cutoff (%g m): it left the box (lost atoms) or was "
                 "deleted, or the bond stretched beyond the reach the cohesion model set (raise it "
                 "with 'communicate single vel yes cutoff C', C in m)",
                 partnerTag, atom->tag[i], comm->cutghostuser);
        error->one(FLERR, message);
      }
      listBond(i, s, j);
    }
  // The state field by field, from the record on whichever atom this rank owns.
  const size_t n = size();
  intactFlags.assign(n, 1);
  stateValues.resize(n * soilbond::kBondStateFieldCount);
  const soilbond::BondStateArrays states = stateArrays();
  for (size_t k = 0; k < n; k++) {
    const double *r = slotAs[k] >= 0 ? record(atomAs[k], slotAs[k]) : record(atomBs[k], slotBs[k]);
    states.store(k, soilbond::BondState::fromHistory(r + kState));
  }
  listCurrent = true;
  listNeighbourBuild = neighbor->ncalls;
}

// Lists the bond of record slot on owned atom i with atom j, unless it rests.
void ParallelBondStore::listBond(int i, int slot, int j)
{
  const int nlocal = atom->nlocal;
  const int *tag = atom->tag;
  if (resting(i, j)) return;
  const int slotOnJ = j < nlocal ? slotOf(j, tag[i]) : -1;
  if (slotOnJ >= 0) listed[static_cast<size_t>(j) * capacity + slotOnJ] = 1;
  const bool iIsA = tag[i] < tag[j];
  atomAs.push_back(iIsA ? i : j);
  atomBs.push_back(iIsA ? j : i);
  slotAs.push_back(iIsA ? slot : slotOnJ);
  slotBs.push_back(iIsA ? slotOnJ : slot);
  strengthFactors.push_back(record(i, slot)[kStrengthFactor]);
}

soilbond::BondState ParallelBondStore::bondState(size_t k)
{
  soilbond::BondState state = stateArrays().load(k);
  if (!intact(k)) state.status = soilbond::BondStatus::Broken;
  return state;
}

void ParallelBondStore::breakBond(size_t k)
{
  intactFlags[k] = 0;
  const int owners[2] = {slotAs[k] >= 0 ? atomAs[k] : -1, slotBs[k] >= 0 ? atomBs[k] : -1};
  for (int side = 0; side < 2; side++)
    if (owners[side] >= 0) {
      intactCount[owners[side]] -= 1.0;
      brokenOwners.push_back(owners[side]);
    }
}

void ParallelBondStore::storeListInRecords()
{
  if (!listCurrent) return;
  listCurrent = false;
  const size_t n = size();
  for (size_t k = 0; k < n; k++) {
    // A broken bond's records take its status Broken and are dropped below.
    double history[kStateSize];
    bondState(k).toHistory(history);
    if (slotAs[k] >= 0) std::copy(history, history + kStateSize, record(atomAs[k], slotAs[k]) + kState);
    if (slotBs[k] >= 0) std::copy(history, history + kStateSize, record(atomBs[k], slotBs[k]) + kState);
  }
  std::sort(brokenOwners.begin(), brokenOwners.end());
  brokenOwners.erase(std::unique(brokenOwners.begin(), brokenOwners.end()), brokenOwners.end());
  for (size_t k = 0; k < brokenOwners.size(); k++) dropBrokenRecords(brokenOwners[k]);
  brokenOwners.clear();
}

void ParallelBondStore::dropBrokenRecords(int i)
{
  const double brokenStatus = static_cast<double>(soilbond::BondStatus::Broken);
  int kept = 0;
  for (int s = 0; s < count[i]; s++) {
    const double *r = record(i, s);
    if (r[kState + soilbond::kHistoryStatus] == brokenStatus) continue;
    if (kept != s) std::copy(r, r + kRecordSize, record(i, kept));
    kept++;
  }
  count[i] = kept;
  copyPartnersFromRecords(i);
}
