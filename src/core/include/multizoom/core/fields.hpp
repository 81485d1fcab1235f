#pragma once
/// The particle field table: one declaration per array of Particles (its name in checkpoints,
/// its dataset in snapshots and zoom records, its component, which particle types carry it, where
/// it is written, the range a file's value must lie in). Every generic operation on particles
/// (resize, permute, copy a row, append, erase, the snapshot, checkpoint and boundary readers and
/// writers, the zoom's splitting) iterates over this table, so that a new field (metallicity,
/// birth time) is one member of Particles and one line below.
#include <cstdint>
#include <limits>
#include <span>
#include <variant>
#include <vector>

#include "multizoom/core/particles.hpp"

namespace multizoom {

/// Where a field goes (bit flags of Field::use).
enum FieldUse : std::uint8_t {
  kInSnapshot = 1,      ///< snapshots (and read from ICs when present)
  kInCheckpoint = 2,    ///< checkpoints (restarts bit for bit)
  kInRecord = 4,        ///< zoom boundary records (inflow and ghosts)
  kInLeanRecord = 8,    ///< also the lean record sets (the near sources: gravity and splitting)
  kGravityOutput = 16,  ///< in snapshots only when the run writes gravity (WriteInfo::with_gravity)
  kIfNonZero = 32,      ///< in snapshots only when some particle of the type has a non-zero value
  kRequired = 64,       ///< checkpoints must hold it (else absent reads as zero); records hold
                        ///< every kInRecord field
  kDerived = 128,       ///< written in snapshots, never read back from a file (derived at output)
};

/// Particle-type masks of Field::types.
inline constexpr std::uint8_t kAllTypes = 0x3f;    ///< every GADGET type
inline constexpr std::uint8_t kGasOnly = 1u << 0;  ///< PartType0
/// Mask of one particle type.
constexpr std::uint8_t type_bit(int t) {
  return static_cast<std::uint8_t>(1u << t);
}

/// A pointer to one array of Particles, of any element type.
using FieldMember =
    std::variant<std::vector<double> Particles::*, std::vector<std::uint64_t> Particles::*,
                 std::vector<std::uint8_t> Particles::*>;

/// One particle field.
struct Field {
  const char* name;     ///< checkpoint dataset (and the field's name in messages)
  FieldMember member;   ///< the array
  const char* dataset;  ///< snapshot / record dataset ("" when none)
  int component;        ///< column within `dataset` (Coordinates: x 0, y 1, z 2)
  int components;       ///< columns of `dataset`
  std::uint8_t types;   ///< particle types that carry it (others: zero, not written)
  std::uint8_t use;     ///< FieldUse flags
  /// Smallest valid value in a snapshot, IC or checkpoint (records check only type and mass).
  double lo = -std::numeric_limits<double>::infinity();
  /// Largest valid value (as for lo).
  double hi = std::numeric_limits<double>::infinity();
};

/// Every field of Particles (checkpoint order; snapshot datasets are written in this order too).
inline constexpr Field kFields[] = {
    {"x", &Particles::x, "Coordinates", 0, 3, kAllTypes,
     kInSnapshot | kInCheckpoint | kInRecord | kInLeanRecord | kRequired},
    {"y", &Particles::y, "Coordinates", 1, 3, kAllTypes,
     kInSnapshot | kInCheckpoint | kInRecord | kInLeanRecord | kRequired},
    {"z", &Particles::z, "Coordinates", 2, 3, kAllTypes,
     kInSnapshot | kInCheckpoint | kInRecord | kInLeanRecord | kRequired},
    {"vx", &Particles::vx, "Velocities", 0, 3, kAllTypes,
     kInSnapshot | kInCheckpoint | kInRecord | kInLeanRecord | kRequired},
    {"vy", &Particles::vy, "Velocities", 1, 3, kAllTypes,
     kInSnapshot | kInCheckpoint | kInRecord | kInLeanRecord | kRequired},
    {"vz", &Particles::vz, "Velocities", 2, 3, kAllTypes,
     kInSnapshot | kInCheckpoint | kInRecord | kInLeanRecord | kRequired},
    {"id", &Particles::id, "ParticleIDs", 0, 1, kAllTypes,
     kInSnapshot | kInCheckpoint | kInRecord | kInLeanRecord | kRequired},
    {"parent_id", &Particles::parent_id, "ParentIDs", 0, 1, kAllTypes,
     kInSnapshot | kInCheckpoint | kInRecord | kIfNonZero},
    {"mass", &Particles::mass, "Masses", 0, 1, kAllTypes,
     kInSnapshot | kInCheckpoint | kInRecord | kInLeanRecord | kRequired, 0.0},
    {"u", &Particles::u, "InternalEnergy", 0, 1, kGasOnly,
     kInSnapshot | kInCheckpoint | kInRecord | kRequired, 0.0},
    {"rho", &Particles::rho, "Density", 0, 1, kGasOnly,
     kInSnapshot | kInCheckpoint | kInRecord | kInLeanRecord | kRequired, 0.0},
    {"hsml", &Particles::hsml, "SmoothingLength", 0, 1, kGasOnly,
     kInSnapshot | kInCheckpoint | kInRecord | kRequired, 0.0},
    {"phase", &Particles::phase, "Phase", 0, 1, kGasOnly,
     kInSnapshot | kInCheckpoint | kInRecord | kRequired, 0.0, 1.0},
    // Metals (gas and stars): absent in older checkpoints and records (zero then).
    {"metallicity", &Particles::metallicity, "Metallicity", 0, 1, kGasOnly | type_bit(4),
     kInSnapshot | kInCheckpoint | kInRecord | kIfNonZero, 0.0, 1.0},
    // Derived from u at each snapshot (not evolved: not checkpointed, not recorded).
    {"temperature", &Particles::temperature, "Temperature", 0, 1, kGasOnly,
     kInSnapshot | kIfNonZero | kDerived, 0.0},
    {"ax", &Particles::ax, "Acceleration", 0, 3, kAllTypes,
     kInSnapshot | kGravityOutput | kInCheckpoint | kInRecord | kRequired},
    {"ay", &Particles::ay, "Acceleration", 1, 3, kAllTypes,
     kInSnapshot | kGravityOutput | kInCheckpoint | kInRecord | kRequired},
    {"az", &Particles::az, "Acceleration", 2, 3, kAllTypes,
     kInSnapshot | kGravityOutput | kInCheckpoint | kInRecord | kRequired},
    {"pot", &Particles::pot, "Potential", 0, 1, kAllTypes,
     kInSnapshot | kGravityOutput | kInCheckpoint | kRequired},
    {"hax", &Particles::hax, "HydroAcceleration", 0, 3, kGasOnly,
     kInCheckpoint | kInRecord | kRequired},
    {"hay", &Particles::hay, "HydroAcceleration", 1, 3, kGasOnly,
     kInCheckpoint | kInRecord | kRequired},
    {"haz", &Particles::haz, "HydroAcceleration", 2, 3, kGasOnly,
     kInCheckpoint | kInRecord | kRequired},
    {"dudt", &Particles::dudt, "DuDt", 0, 1, kGasOnly, kInCheckpoint | kInRecord | kRequired},
    {"type", &Particles::type, "ParticleType", 0, 1, kAllTypes,
     kInCheckpoint | kInRecord | kInLeanRecord | kRequired, 0.0, kNumTypes - 1},
};

/// Calls f(array, field) for every field of p (array: std::vector<T>&, T the field's type).
template <class P, class F>
void for_each_field(P& p, F&& f) {
  for (const Field& fl : kFields) std::visit([&](auto m) { f(p.*m, fl); }, fl.member);
}

/// Calls f(dst_array, src_array, field) for the same field of two particle sets.
template <class F>
void for_each_field_pair(Particles& dst, const Particles& src, F&& f) {
  for (const Field& fl : kFields) std::visit([&](auto m) { f(dst.*m, src.*m, fl); }, fl.member);
}

/// Bytes of one particle in memory (every field).
std::size_t particle_bytes();

/// Copies particle i of src into row o of dst (every field).
void copy_row(Particles& dst, std::size_t o, const Particles& src, std::size_t i);

/// A new set holding the particles idx of src, in that order.
Particles select(const Particles& src, std::span<const std::size_t> idx);

/// Appends every particle of src to dst.
void append(Particles& dst, const Particles& src);

/// Keeps the particles i for which keep(i) holds, in order; returns the number removed. keep(i)
/// is asked in increasing i while row i still holds particle i (rows below i may already hold
/// kept particles moved down): it must read row i only.
template <class Keep>
std::size_t keep_if(Particles& p, Keep&& keep) {
  std::size_t w = 0;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!keep(i)) continue;
    if (w != i) copy_row(p, w, p, i);
    ++w;
  }
  if (w != n) p.resize(w);
  return n - w;
}

}  // namespace multizoom
