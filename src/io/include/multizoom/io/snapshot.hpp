#pragma once
/// HDF5 snapshots and initial conditions in the GADGET-4 layout (see docs/io.md): read with
/// validation, written atomically (temporary name, then rename).
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "multizoom/core/particles.hpp"
#include "multizoom/core/units.hpp"

namespace multizoom::io {

/// Call first in a program that writes files: HDF5 then registers no exit handler. After a lost
/// write (a full disk) the library cannot close the damaged file, and its exit handler would crash
/// trying again instead of letting the process exit with its error status.
void prepare_hdf5();

/// Header and unit information of a snapshot file.
struct SnapshotInfo {
  double time = 0.0;                           ///< /Header/Time
  double redshift = 0.0;                       ///< /Header/Redshift
  std::array<double, 3> box{0, 0, 0};          ///< /Header/BoxSize (3 equal values for a cube)
  std::array<double, kNumTypes> mass_table{};  ///< /Header/MassTable
  bool has_units = false;                      ///< a unit system was found in /Parameters or /Units
  Units units;                                 ///< that unit system
};

/// A snapshot read into memory.
struct Snapshot {
  Particles particles;  ///< particles, type by type in file order
  SnapshotInfo info;    ///< header
};

/// Reads a GADGET-4 layout HDF5 file: masses from MassTable where `Masses` is absent, float32 or
/// float64 vectors, 32 or 64 bit IDs, header arrays of any length up to 6. Validates shapes,
/// finiteness, positive masses and unique IDs. Throws InputError naming file and dataset.
Snapshot read_snapshot(const std::filesystem::path& file);

/// Checks that every position lies inside the periodic box [0, L) per axis; positions exactly at
/// L (rounding of single-precision files) are wrapped to 0. Throws InputError naming the file.
void check_inside_box(Particles& p, const std::array<double, 3>& box, const std::string& file);

/// A group of its own in a snapshot file: one 2-D float64 dataset (rows x cols, row-major) and
/// numeric attributes on the group (e.g. the multi-level ICs' /Displacement/Grid, docs/ics.md).
struct ExtraGroup {
  std::string group;         ///< group name under the file's root
  std::string dataset;       ///< dataset name inside it
  std::uint64_t rows = 0;    ///< dataset rows
  std::uint64_t cols = 0;    ///< dataset columns
  std::vector<double> data;  ///< rows * cols values, row-major
  std::vector<std::pair<std::string, std::vector<double>>> attributes;  ///< group attributes
};

/// What a snapshot records besides the particles.
struct WriteInfo {
  double time = 0.0;                   ///< simulation time (scale factor when comoving)
  double redshift = 0.0;               ///< redshift (0 when not comoving)
  std::array<double, 3> box{0, 0, 0};  ///< box size; all zero for an isolated run
  Units units;                         ///< unit system, written to /Parameters and /Units
  std::vector<std::pair<std::string, double>> numbers;       ///< extra /Parameters attributes
  std::vector<std::pair<std::string, std::string>> strings;  ///< extra /Parameters attributes
  bool with_gravity = true;  ///< also write Acceleration and Potential
  /// Datasets of kIfNonZero fields written even when every value is zero.
  std::vector<std::string> always;
  /// Extra /Header attributes (e.g. GADGET's Omega0, OmegaLambda, HubbleParam of a cosmological
  /// run, by which yt recognises one).
  std::vector<std::pair<std::string, double>> header_numbers;
  std::vector<ExtraGroup> extra;  ///< further groups written after the particles
};

/// Writes particles in the GADGET-4 layout: groups PartTypeN with Coordinates, Velocities,
/// ParticleIDs, Masses (float64 / uint64). Atomic: written as FILE.tmp then renamed.
void write_snapshot(const std::filesystem::path& file, const Particles& p, const WriteInfo& info);

/// Reads `group`/`dataset` of `file` (a 2-D float64 dataset) with the named attributes of the
/// group. Throws InputError naming the file and the missing or malformed group, dataset or
/// attribute.
ExtraGroup read_extra_group(const std::filesystem::path& file, const std::string& group,
                            const std::string& dataset, const std::vector<std::string>& attributes);

/// Writes the output of `multizoom accel`: per PartTypeN group, ParticleIDs, Acceleration (N x 3)
/// and Potential (N). Atomic.
void write_accelerations(const std::filesystem::path& file, const Particles& p,
                         const WriteInfo& info);

/// Human-readable summary of any HDF5 file multizoom writes or reads (for `multizoom info`).
std::string describe_file(const std::filesystem::path& file);

}  // namespace multizoom::io
