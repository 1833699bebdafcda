// SPDX-License-Identifier: GPL-2.0-or-later
// The parallel bonds of fix parallel_bond/create: a record of each bond on both of its atoms,
// which moves with the atom to another MPI rank and into restart files, and the list of bonds
// that the force pass advances, rebuilt from the records after every neighbour build so that the
// pair loop carries no bond state (src_extension/README.md, "Where the bonds live").
#ifndef SOIL_PARALLEL_BOND_STORE_H
#define SOIL_PARALLEL_BOND_STORE_H

#include <cstddef>
#include <vector>

#include "parallel_bond_batch.h"
#include "pointers.h"

namespace LAMMPS_NS {

class ParallelBondStore : protected Pointers {
 public:
  // A record: the partner's atom ID, the bond's strength factor, its state in BondState's
  // history layout. Both atoms hold the same record; the lower-ID atom is the kernel's A.
  enum : int {
    kPartner = 0,
    kStrengthFactor = 1,
    kState = 2,
    kStateSize = soilbond::BondState::kHistorySize,
    kRecordSize = kState + kStateSize
  };

  explicit ParallelBondStore(LAMMPS *lmp);

  // --- the per-atom records (the fix's atom callbacks) ---
  void grow(int nmax);
  void copy(int from, int to);
  // The atom's records as [count, records...]: for exchange and restart alike.
  int pack(int i, double *buffer);
  int unpack(int i, const double *buffer);  // returns the doubles read
  int packedSize(int i) const { return 1 + count[i] * kRecordSize; }
  int largestPackedSize() const;  // over this rank's atoms
  double memoryUsage() const
  {
    return (records.capacity() + intactCount.capacity() + stateValues.capacity() + strengthFactors.capacity()) *
               sizeof(double) +
           (count.capacity() + partnerTags.capacity() + atomAs.capacity() + atomBs.capacity() + slotAs.capacity() + slotBs.capacity()) *
               sizeof(int) +
           intactFlags.capacity();
  }
  // Intact bonds per owned atom (the fix's per-atom vector); valid for 0..nmax-1.
  double *intactBondCounts() { return intactCount.empty() ? NULL : &intactCount[0]; }

  // --- creation, in a force pass, for an atom this rank owns ---
  bool holdsBond(int i, int partnerTag) const;
  void addBond(int i, int partnerTag, double strengthFactor, const soilbond::BondState &state);

  // --- the list the force pass advances ---
  // Brings the list up to date: rebuilt after a neighbour build or new bonds. Bonds whose two
  // atoms both have restingGroupBit (the active zone's frozen particles) are left out; their
  // records keep their state.
  void prepareList();
  void setRestingGroupBit(int bit) { restingGroupBit = bit; }
  // Writes the list's states into the records and drops the broken bonds' records; the list is
  // rebuilt at the next prepareList. Before atoms move between ranks or into a file.
  void storeListInRecords();
  // Bond k of the list joins atoms atomA(k) (the lower ID, the kernel's A) and atomB(k).
  size_t size() const { return atomAs.size(); }
  int atomA(size_t k) const { return atomAs[k]; }
  int atomB(size_t k) const { return atomBs[k]; }
  bool intact(size_t k) const { return intactFlags[k] != 0; }
  double strengthFactor(size_t k) const { return strengthFactors[k]; }
  // The listed bonds' state, field by field, read and written in place by the kernel's batches.
  soilbond::BondStateArrays stateArrays()
  {
    const soilbond::BondStateArrays arrays = {stateValues.empty() ? NULL : &stateValues[0], size()};
    return arrays;
  }
  soilbond::BondState bondState(size_t k);
  // Counted off its atoms now, its records dropped at the next storeListInRecords.
  void breakBond(size_t k);

 private:
  // data(), not [], so that an atom's empty row is a valid pointer also before any record exists.
  double *record(int i, int slot) { return records.data() + static_cast<size_t>(i) * stride + slot * kRecordSize; }
  int *partnersOf(int i) { return partnerTags.data() + static_cast<size_t>(i) * capacity; }
  const int *partnersOf(int i) const { return partnerTags.data() + static_cast<size_t>(i) * capacity; }
  void copyPartnersFromRecords(int i);
  void reserve(int bondsPerAtom);
  int findSlot(int i, int partnerTag) const;  // -1: none
  int slotOf(int i, int partnerTag);          // the bond's record must be there
  void listBond(int i, int slot, int j);
  bool resting(int i, int j) const;
  void buildList();
  void dropBrokenRecords(int i);

  int nmax;
  int capacity;  // records per atom this rank has room for
  size_t stride;  // capacity * kRecordSize
  int restingGroupBit;
  std::vector<double> records;  // nmax rows of stride doubles
  // The records' partner IDs again, nmax rows of capacity: the list is built and records are
  // found from these 4 bytes per record, not from the records' scattered cache lines.
  std::vector<int> partnerTags;
  std::vector<int> count;       // records per atom
  std::vector<double> intactCount;  // intact bonds per atom: count less those broken since the list was built
  bool listCurrent;             // the list holds the newest state and matches the records' slots
  bigint listNeighbourBuild;    // neighbor->ncalls when the list was built
  // The list: per bond its atoms (A the lower ID), the slots of its records on A and B (-1 on a
  // ghost), intact flag, strength factor and state (soilbond::BondStateArrays, stride size()).
  std::vector<int> atomAs, atomBs, slotAs, slotBs;
  std::vector<unsigned char> intactFlags;
  std::vector<double> strengthFactors;
  std::vector<double> stateValues;
  std::vector<unsigned char> listed;  // per record slot of the owned atoms, while the list is built
  std::vector<int> brokenOwners;  // owned atoms with broken records to drop
};

}  // namespace LAMMPS_NS

#endif
