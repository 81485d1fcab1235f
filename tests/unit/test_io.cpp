// Unit tests of multizoom_io: snapshot round trips, reading GADGET-4's own files (checked against
// an independent reading with the HDF5 C API), rejection of bad files, the periodic-box check and
// checkpoints.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "multizoom/core/error.hpp"
#include "multizoom/core/particles.hpp"
#include "multizoom/io/checkpoint.hpp"
#include "multizoom/io/snapshot.hpp"

#ifndef MULTIZOOM_TEST_DATA
#error "MULTIZOOM_TEST_DATA (the tests/data folder) must be defined"
#endif

namespace mz = multizoom;
namespace io = multizoom::io;
namespace fs = std::filesystem;

namespace {

const fs::path kData = MULTIZOOM_TEST_DATA;
const fs::path kGadgetSnap = kData / "gadget4-box" / "snap_N32_L20_z0.hdf5";
const fs::path kGadgetIcs = kData / "gadget4-box" / "ics_N32_L20_z45.hdf5";

#define EXPECT_HAS(msg, part) EXPECT_NE((msg).find(part), std::string::npos) << "message: " << (msg)

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// A fresh, empty folder for one test.
fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::path(testing::TempDir()) /
                     ("multizoom_test_io_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const mz::InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected InputError, nothing was thrown";
  return "";
}

// ---- Minimal independent HDF5 C API helpers (no multizoom code involved) ----

struct H5Id {
  hid_t id;
  herr_t (*close)(hid_t);
  H5Id(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  ~H5Id() {
    if (id >= 0) close(id);
  }
  H5Id(const H5Id&) = delete;
  H5Id& operator=(const H5Id&) = delete;
  operator hid_t() const { return id; }
};

template <class T>
std::vector<T> h5_read_dataset(const fs::path& file, const char* name, hid_t mem_type) {
  H5Id f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  EXPECT_GE(f.id, 0);
  H5Id d(H5Dopen2(f, name, H5P_DEFAULT), H5Dclose);
  EXPECT_GE(d.id, 0) << name;
  H5Id s(H5Dget_space(d), H5Sclose);
  std::vector<T> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s)));
  EXPECT_GE(H5Dread(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0) << name;
  return v;
}

std::vector<double> h5_read_attr(const fs::path& file, const char* obj, const char* name) {
  H5Id f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  H5Id a(H5Aopen_by_name(f, obj, name, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  EXPECT_GE(a.id, 0) << obj << "@" << name;
  H5Id s(H5Aget_space(a), H5Sclose);
  std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s)));
  EXPECT_GE(H5Aread(a, H5T_NATIVE_DOUBLE, v.data()), 0);
  return v;
}

std::vector<hsize_t> h5_shape(const fs::path& file, const char* name) {
  H5Id f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (H5Lexists(f, name, H5P_DEFAULT) <= 0) return {};
  H5Id d(H5Dopen2(f, name, H5P_DEFAULT), H5Dclose);
  H5Id s(H5Dget_space(d), H5Sclose);
  std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(s)));
  H5Sget_simple_extent_dims(s, dims.data(), nullptr);
  return dims;
}

void h5_attr(hid_t loc, const char* name, hid_t file_type, hid_t mem_type, const void* data,
             hsize_t n, bool scalar = false) {
  H5Id s(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), H5Sclose);
  H5Id a(H5Acreate2(loc, name, file_type, s, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  ASSERT_GE(H5Awrite(a, mem_type, data), 0);
}

void h5_dataset(hid_t loc, const char* name, hid_t file_type, hid_t mem_type, const void* data,
                const std::vector<hsize_t>& dims) {
  H5Id s(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  H5Id d(H5Dcreate2(loc, name, file_type, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  ASSERT_GE(d.id, 0);
  ASSERT_GE(H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), 0);
}

// A small GADGET-layout file of dark-matter particles written with the C API; each field can be
// broken to test one check of the reader.
struct Gadget {
  std::vector<std::uint64_t> npart = {0, 4};
  std::vector<std::uint64_t> ntotal = {0, 4};
  std::vector<double> mass_table = {0, 0};
  std::vector<double> box = {10.0};
  std::int32_t num_files = 1;
  bool header = true;
  bool group = true;
  std::vector<double> pos = {1, 2, 3, 4, 5, 6, 7, 8, 9, 1.5, 2.5, 3.5};
  std::vector<hsize_t> pos_dims = {4, 3};
  bool with_pos = true;
  std::vector<double> vel = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, -1, -2, -3};
  bool with_vel = true;
  std::vector<std::uint64_t> ids = {1, 2, 3, 4};
  bool float_ids = false;
  std::vector<double> mass = {1, 1, 2, 2};
  bool with_mass = true;

  void write(const fs::path& file) const {
    H5Id f(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    ASSERT_GE(f.id, 0);
    if (header) {
      H5Id h(H5Gcreate2(f, "Header", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
      h5_attr(h, "NumPart_ThisFile", H5T_STD_U64LE, H5T_NATIVE_UINT64, npart.data(), npart.size());
      h5_attr(h, "NumPart_Total", H5T_STD_U64LE, H5T_NATIVE_UINT64, ntotal.data(), ntotal.size());
      h5_attr(h, "MassTable", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, mass_table.data(),
              mass_table.size());
      h5_attr(h, "BoxSize", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, box.data(), box.size(),
              box.size() == 1);
      h5_attr(h, "NumFilesPerSnapshot", H5T_STD_I32LE, H5T_NATIVE_INT32, &num_files, 1, true);
      const double time = 0.5;
      h5_attr(h, "Time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &time, 1, true);
    }
    if (!group) return;
    H5Id g(H5Gcreate2(f, "PartType1", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    const hsize_t n = ids.size();
    if (with_pos)
      h5_dataset(g, "Coordinates", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, pos.data(), pos_dims);
    if (with_vel)
      h5_dataset(g, "Velocities", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, vel.data(),
                 {vel.size() / 3, 3});
    if (float_ids) {
      std::vector<double> f_ids(ids.begin(), ids.end());
      h5_dataset(g, "ParticleIDs", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, f_ids.data(), {n});
    } else {
      h5_dataset(g, "ParticleIDs", H5T_STD_U64LE, H5T_NATIVE_UINT64, ids.data(), {n});
    }
    if (with_mass)
      h5_dataset(g, "Masses", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, mass.data(), {mass.size()});
  }
};

// Particles of three types with full-precision random values and IDs above 2^53 (which a
// conversion through double would corrupt).
mz::Particles random_particles(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  mz::Particles p;
  const std::uint8_t types[] = {1, 0, 4, 1, 1};
  for (std::size_t i = 0; i < n; ++i) {
    p.push_back(types[i % 5], (std::uint64_t{1} << 60) + 7 * i, 1e-3 * (1.5 + u(rng)),
                {u(rng), 1e5 * u(rng), 1e-7 * u(rng)}, {u(rng), u(rng), -u(rng)});
    p.ax[i] = u(rng);
    p.ay[i] = u(rng);
    p.az[i] = u(rng);
    p.pot[i] = -1.0 - u(rng);
  }
  p.x[0] = -0.0;  // signed zero must survive
  p.vy[1] = std::numeric_limits<double>::denorm_min();
  return p;
}

// The order read_snapshot returns: type by type, file (= memory) order within a type.
std::vector<std::size_t> type_order(const mz::Particles& p) {
  std::vector<std::size_t> idx;
  for (int t = 0; t < mz::kNumTypes; ++t)
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.type[i] == t) idx.push_back(i);
  return idx;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Snapshot round trip

TEST(Snapshot, WriteThenReadIsExact) {
  const fs::path d = temp_dir("roundtrip");
  const mz::Particles p = random_particles(503, 1);
  io::WriteInfo w;
  w.time = 0.123456789012345678;
  w.redshift = 0.0;
  w.box = {0, 0, 0};
  w.units = mz::Units::from_cgs(3.085678e21, 1.989e43, 1e5);
  w.numbers = {{"Softening", 0.01}};
  w.strings = {{"GravitySolver", "direct"}};
  io::write_snapshot(d / "snap.hdf5", p, w);
  EXPECT_EQ(listing(d), std::vector<std::string>{"snap.hdf5"});  // no snap.hdf5.tmp left

  const io::Snapshot s = io::read_snapshot(d / "snap.hdf5");
  const auto order = type_order(p);
  ASSERT_EQ(s.particles.size(), p.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t i = order[k];
    ASSERT_EQ(s.particles.type[k], p.type[i]) << k;
    ASSERT_EQ(s.particles.id[k], p.id[i]) << k;
    ASSERT_TRUE(same_bits(s.particles.x[k], p.x[i])) << k;
    ASSERT_TRUE(same_bits(s.particles.y[k], p.y[i])) << k;
    ASSERT_TRUE(same_bits(s.particles.z[k], p.z[i])) << k;
    ASSERT_TRUE(same_bits(s.particles.vx[k], p.vx[i])) << k;
    ASSERT_TRUE(same_bits(s.particles.vy[k], p.vy[i])) << k;
    ASSERT_TRUE(same_bits(s.particles.vz[k], p.vz[i])) << k;
    ASSERT_TRUE(same_bits(s.particles.mass[k], p.mass[i])) << k;
  }
  EXPECT_EQ(s.particles.count_by_type(), p.count_by_type());
  EXPECT_TRUE(same_bits(s.info.time, w.time));
  EXPECT_EQ(s.info.redshift, 0.0);
  EXPECT_EQ(s.info.box, w.box);
  EXPECT_TRUE(s.info.has_units);
  EXPECT_TRUE(s.info.units.physical);
  EXPECT_EQ(s.info.units.length_in_cm, w.units.length_in_cm);
  EXPECT_EQ(s.info.units.mass_in_g, w.units.mass_in_g);
  EXPECT_EQ(s.info.units.velocity_in_cm_per_s, w.units.velocity_in_cm_per_s);
  EXPECT_EQ(s.info.units.G, w.units.G);

  // Accelerations and potentials are written too (read independently, they match bit for bit).
  const fs::path f = d / "snap.hdf5";
  EXPECT_EQ(h5_shape(f, "/PartType1/Acceleration"),
            (std::vector<hsize_t>{p.count_by_type()[1], 3}));
  const auto pot4 = h5_read_dataset<double>(f, "/PartType4/Potential", H5T_NATIVE_DOUBLE);
  std::vector<double> want;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == 4) want.push_back(p.pot[i]);
  EXPECT_EQ(pot4, want);
  EXPECT_EQ(h5_read_attr(f, "/Parameters", "Softening"), std::vector<double>{0.01});
  fs::remove_all(d);
}

TEST(Snapshot, IdealisedUnitsNonCubicBoxAndNoGravity) {
  const fs::path d = temp_dir("idealised");
  mz::Particles p = random_particles(10, 2);
  for (auto& v : p.x) v = std::abs(v);
  io::WriteInfo w;
  w.time = 2.0;
  w.redshift = 1.5;
  w.box = {1.0, 2.0e5, 3.0};
  w.units = mz::Units::idealised(2.5);
  w.with_gravity = false;
  io::write_snapshot(d / "s.hdf5", p, w);
  const io::Snapshot s = io::read_snapshot(d / "s.hdf5");
  EXPECT_EQ(s.info.box, w.box);
  EXPECT_EQ(s.info.time, 2.0);
  EXPECT_EQ(s.info.redshift, 1.5);
  EXPECT_TRUE(s.info.has_units);
  EXPECT_EQ(s.info.units.G, 2.5);  // recorded G kept even though it contradicts the cgs triple
  EXPECT_FALSE(s.info.units.physical);
  EXPECT_TRUE(h5_shape(d / "s.hdf5", "/PartType1/Acceleration").empty());
  EXPECT_TRUE(h5_shape(d / "s.hdf5", "/PartType1/Potential").empty());
  EXPECT_EQ(h5_read_attr(d / "s.hdf5", "/Header", "BoxSize"),
            (std::vector<double>{1.0, 2.0e5, 3.0}));
  fs::remove_all(d);
}

TEST(Snapshot, EmptyParticleSetRoundTrips) {
  const fs::path d = temp_dir("empty");
  io::write_snapshot(d / "e.hdf5", mz::Particles{}, io::WriteInfo{});
  const io::Snapshot s = io::read_snapshot(d / "e.hdf5");
  EXPECT_EQ(s.particles.size(), 0u);
  fs::remove_all(d);
}

TEST(Snapshot, OverwritesAtomicallyAndFailsCleanly) {
  const fs::path d = temp_dir("atomic");
  io::write_snapshot(d / "s.hdf5", random_particles(5, 3), io::WriteInfo{});
  io::write_snapshot(d / "s.hdf5", random_particles(7, 4), io::WriteInfo{});
  EXPECT_EQ(io::read_snapshot(d / "s.hdf5").particles.size(), 7u);
  EXPECT_EQ(listing(d), std::vector<std::string>{"s.hdf5"});
  // Writing into a folder that does not exist is a RunError and leaves nothing behind.
  EXPECT_THROW(
      io::write_snapshot(d / "missing" / "s.hdf5", random_particles(5, 3), io::WriteInfo{}),
      mz::RunError);
  EXPECT_EQ(listing(d), std::vector<std::string>{"s.hdf5"});
  fs::remove_all(d);
}

TEST(Snapshot, WriteAccelerations) {
  const fs::path d = temp_dir("accel");
  const mz::Particles p = random_particles(20, 5);
  io::write_accelerations(d / "a.hdf5", p, io::WriteInfo{});
  EXPECT_EQ(listing(d), std::vector<std::string>{"a.hdf5"});
  const fs::path f = d / "a.hdf5";
  std::vector<double> ax1, pot1;
  std::vector<std::uint64_t> id1;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == 1) {
      ax1.insert(ax1.end(), {p.ax[i], p.ay[i], p.az[i]});
      pot1.push_back(p.pot[i]);
      id1.push_back(p.id[i]);
    }
  EXPECT_EQ(h5_read_dataset<double>(f, "/PartType1/Acceleration", H5T_NATIVE_DOUBLE), ax1);
  EXPECT_EQ(h5_read_dataset<double>(f, "/PartType1/Potential", H5T_NATIVE_DOUBLE), pot1);
  EXPECT_EQ(h5_read_dataset<std::uint64_t>(f, "/PartType1/ParticleIDs", H5T_NATIVE_UINT64), id1);
  EXPECT_TRUE(h5_shape(f, "/PartType1/Coordinates").empty());
  fs::remove_all(d);
}

TEST(Snapshot, DescribeFile) {
  const std::string s = io::describe_file(kGadgetSnap);
  EXPECT_HAS(s, "32768 particles");
  EXPECT_HAS(s, "/PartType1/Coordinates");
  EXPECT_HAS(s, "32768 x 3");
  EXPECT_HAS(s, "float32");
}

// ---------------------------------------------------------------------------------------------
// GADGET-4's own files

TEST(Gadget4, SnapshotMatchesIndependentReading) {
  const io::Snapshot s = io::read_snapshot(kGadgetSnap);
  const mz::Particles& p = s.particles;
  constexpr std::size_t n = 32768;
  ASSERT_EQ(p.size(), n);
  EXPECT_EQ(p.count_by_type()[1], n);

  // Header, read independently with the C API.
  const auto mt = h5_read_attr(kGadgetSnap, "/Header", "MassTable");
  ASSERT_EQ(mt.size(), 2u);  // GADGET-4 writes one entry per compiled type
  // MassTable[1] is the mean matter density of the box per particle, Omega0 rho_crit L^3 / N with
  // rho_crit = 3 H0^2 / (8 pi G): from the file's own /Parameters and GADGET-4's G_cgs = 6.6738e-8
  // this is 2.03229 (the value to quote). Tolerance 1e-6 relative: GADGET-4 derives H0 in internal
  // units from its own constant for 100 km/s/Mpc (3.2407789e-18 s^-1), agreeing with the
  // `Hubble` parameter to about 1e-7.
  {
    const double omega0 = h5_read_attr(kGadgetSnap, "/Parameters", "Omega0").at(0);
    const double hubble = h5_read_attr(kGadgetSnap, "/Parameters", "Hubble").at(0);
    const double ul = h5_read_attr(kGadgetSnap, "/Parameters", "UnitLength_in_cm").at(0);
    const double um = h5_read_attr(kGadgetSnap, "/Parameters", "UnitMass_in_g").at(0);
    const double uv = h5_read_attr(kGadgetSnap, "/Parameters", "UnitVelocity_in_cm_per_s").at(0);
    const double g_int = 6.6738e-8 * um * (ul / uv) * (ul / uv) / (ul * ul * ul);
    const double rho_crit = 3 * hubble * hubble / (8 * std::numbers::pi * g_int);
    const double want = omega0 * rho_crit * 20.0 * 20.0 * 20.0 / 32768.0;
    EXPECT_NEAR(mt[1], want, 1e-6 * want);
    EXPECT_NEAR(mt[1], 2.03229, 5e-6);  // as printed (6 digits)
  }
  EXPECT_EQ(s.info.mass_table[1], mt[1]);
  EXPECT_EQ(s.info.mass_table[0], 0.0);
  EXPECT_EQ(s.info.mass_table[5], 0.0);
  EXPECT_EQ(s.info.box, (std::array<double, 3>{20, 20, 20}));
  EXPECT_EQ(s.info.time, h5_read_attr(kGadgetSnap, "/Header", "Time").at(0));
  EXPECT_EQ(s.info.time, 1.0);  // z = 0
  EXPECT_EQ(s.info.redshift, h5_read_attr(kGadgetSnap, "/Header", "Redshift").at(0));
  EXPECT_TRUE(s.info.has_units);
  EXPECT_EQ(s.info.units.length_in_cm,
            h5_read_attr(kGadgetSnap, "/Parameters", "UnitLength_in_cm").at(0));
  EXPECT_EQ(s.info.units.mass_in_g,
            h5_read_attr(kGadgetSnap, "/Parameters", "UnitMass_in_g").at(0));
  EXPECT_EQ(s.info.units.velocity_in_cm_per_s,
            h5_read_attr(kGadgetSnap, "/Parameters", "UnitVelocity_in_cm_per_s").at(0));
  // GADGET-4 writes GravityConstantInternal = 0 (derived); G then comes from the cgs units:
  // Mpc, 1e10 Msun, km/s give 43.02 (1000 times smaller than for kpc).
  EXPECT_NEAR(s.info.units.G, 43.0219, 1e-4);

  // Every mass is MassTable[1] (no Masses dataset in the file).
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(p.mass[i], mt[1]) << i;

  // Positions and velocities: the file's float32 values converted to double, exactly.
  const auto pos = h5_read_dataset<float>(kGadgetSnap, "/PartType1/Coordinates", H5T_NATIVE_FLOAT);
  const auto vel = h5_read_dataset<float>(kGadgetSnap, "/PartType1/Velocities", H5T_NATIVE_FLOAT);
  const auto ids =
      h5_read_dataset<std::uint32_t>(kGadgetSnap, "/PartType1/ParticleIDs", H5T_NATIVE_UINT32);
  ASSERT_EQ(pos.size(), 3 * n);
  ASSERT_EQ(vel.size(), 3 * n);
  ASSERT_EQ(ids.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(p.x[i], static_cast<double>(pos[3 * i])) << i;
    ASSERT_EQ(p.y[i], static_cast<double>(pos[3 * i + 1])) << i;
    ASSERT_EQ(p.z[i], static_cast<double>(pos[3 * i + 2])) << i;
    ASSERT_EQ(p.vx[i], static_cast<double>(vel[3 * i])) << i;
    ASSERT_EQ(p.vy[i], static_cast<double>(vel[3 * i + 1])) << i;
    ASSERT_EQ(p.vz[i], static_cast<double>(vel[3 * i + 2])) << i;
    ASSERT_EQ(p.id[i], ids[i]) << i;
  }
  // IDs: a permutation of 1..32768 (the particles are in GADGET-4's spatial order, not ID order).
  std::vector<std::uint64_t> sorted = p.id;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(sorted[i], i + 1);
  EXPECT_FALSE(std::is_sorted(p.id.begin(), p.id.end()));

  // Everything lies inside the periodic box, as GADGET-4 wraps positions.
  mz::Particles copy = p;
  EXPECT_NO_THROW(io::check_inside_box(copy, s.info.box, kGadgetSnap.string()));
}

TEST(Gadget4, InitialConditionsAreReadable) {
  const io::Snapshot s = io::read_snapshot(kGadgetIcs);
  EXPECT_EQ(s.particles.size(), 32768u);
  EXPECT_EQ(s.info.box, (std::array<double, 3>{20, 20, 20}));
  // z = 45: the scale factor is 1/46.
  EXPECT_NEAR(s.info.time, 1.0 / 46.0, 1e-12);
  EXPECT_EQ(s.particles.mass[0], s.info.mass_table[1]);
}

// ---------------------------------------------------------------------------------------------
// Bad files: InputError naming the file and, where the reader gets that far, the dataset.

class BadFile : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = temp_dir(testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(dir_); }
  // Writes `g`, reads it back and returns the InputError message, checking it names the file.
  std::string error_of(const Gadget& g) {
    const fs::path f = dir_ / "bad.hdf5";
    g.write(f);
    const std::string m = input_error([&] { io::read_snapshot(f); });
    EXPECT_HAS(m, f.string());
    return m;
  }
  fs::path dir_;
};

TEST_F(BadFile, ValidBaselineIsAccepted) {
  // The unbroken file reads fine, so every failure below is caused by its one defect.
  const Gadget g;
  g.write(dir_ / "good.hdf5");
  const io::Snapshot s = io::read_snapshot(dir_ / "good.hdf5");
  ASSERT_EQ(s.particles.size(), 4u);
  EXPECT_EQ(s.particles.z[3], 3.5);
  EXPECT_EQ(s.particles.vz[3], -3.0);
  EXPECT_EQ(s.particles.mass[2], 2.0);
  EXPECT_EQ(s.info.time, 0.5);
  EXPECT_FALSE(s.info.has_units);
}

TEST_F(BadFile, NaNCoordinate) {
  Gadget g;
  g.pos[7] = std::nan("");
  const std::string m = error_of(g);
  EXPECT_HAS(m, "/PartType1/Coordinates");
  EXPECT_HAS(m, "non-finite");
  EXPECT_HAS(m, "particle 2");
}

TEST_F(BadFile, InfiniteVelocity) {
  Gadget g;
  g.vel[0] = -INFINITY;
  const std::string m = error_of(g);
  EXPECT_HAS(m, "/PartType1/Velocities");
  EXPECT_HAS(m, "non-finite");
}

TEST_F(BadFile, NegativeMass) {
  Gadget g;
  g.mass[1] = -1.0;
  const std::string m = error_of(g);
  EXPECT_HAS(m, "/PartType1/Masses");
  EXPECT_HAS(m, "not positive");
  EXPECT_HAS(m, "ID 2");
}

TEST_F(BadFile, ZeroMass) {
  Gadget g;
  g.mass[3] = 0.0;
  EXPECT_HAS(error_of(g), "/PartType1/Masses");
}

TEST_F(BadFile, NaNMass) {
  Gadget g;
  g.mass[0] = std::nan("");
  const std::string m = error_of(g);
  EXPECT_HAS(m, "/PartType1/Masses");
  EXPECT_HAS(m, "non-finite");
}

TEST_F(BadFile, MassTableUsedWithoutMasses) {
  Gadget g;
  g.with_mass = false;
  g.mass_table = {0, 0.25};
  g.write(dir_ / "mt.hdf5");
  const io::Snapshot s = io::read_snapshot(dir_ / "mt.hdf5");
  for (double m : s.particles.mass) EXPECT_EQ(m, 0.25);
  g.mass_table = {0, 0};
  const std::string m = error_of(g);
  EXPECT_HAS(m, "/PartType1/Masses");
  EXPECT_HAS(m, "MassTable[1]");
}

TEST_F(BadFile, DuplicateIDs) {
  Gadget g;
  g.ids = {5, 9, 5, 7};
  const std::string m = error_of(g);
  EXPECT_HAS(m, "ParticleIDs");
  EXPECT_HAS(m, "not unique");
  EXPECT_HAS(m, "ID 5");
}

TEST_F(BadFile, FloatingPointIDs) {
  Gadget g;
  g.float_ids = true;
  const std::string m = error_of(g);
  EXPECT_HAS(m, "/PartType1/ParticleIDs");
  EXPECT_HAS(m, "unexpected data type");
}

TEST_F(BadFile, MissingCoordinates) {
  Gadget g;
  g.with_pos = false;
  const std::string m = error_of(g);
  EXPECT_HAS(m, "/PartType1");
  EXPECT_HAS(m, "'Coordinates' is missing");
}

TEST_F(BadFile, MissingVelocities) {
  Gadget g;
  g.with_vel = false;
  EXPECT_HAS(error_of(g), "'Velocities' is missing");
}

TEST_F(BadFile, CoordinatesShapeMismatch) {
  Gadget g;
  g.pos.resize(8);
  g.pos_dims = {4, 2};
  const std::string m = error_of(g);
  EXPECT_HAS(m, "/PartType1/Coordinates");
  EXPECT_HAS(m, "shape (4, 2) does not match 4 particles x 3");
}

TEST_F(BadFile, CoordinatesFlat) {
  Gadget g;
  g.pos_dims = {12};
  const std::string m = error_of(g);
  EXPECT_HAS(m, "/PartType1/Coordinates");
  EXPECT_HAS(m, "shape (12)");
}

TEST_F(BadFile, HeaderCountDiffersFromDatasets) {
  Gadget g;
  g.npart = {0, 5};
  g.ntotal = {0, 5};
  const std::string m = error_of(g);
  EXPECT_HAS(m, "/PartType1/Coordinates");
  EXPECT_HAS(m, "5 particles");
}

TEST_F(BadFile, NumPartTotalDiffers) {
  Gadget g;
  g.ntotal = {0, 8};
  const std::string m = error_of(g);
  EXPECT_HAS(m, "NumPart_Total[1]");
}

TEST_F(BadFile, MissingGroupOrHeader) {
  Gadget g;
  g.group = false;
  EXPECT_HAS(error_of(g), "/PartType1 is missing");
  Gadget h;
  h.header = false;
  EXPECT_HAS(error_of(h), "/Header is missing");
}

TEST_F(BadFile, MultiFileAndHeaderArrays) {
  Gadget g;
  g.num_files = 2;
  EXPECT_HAS(error_of(g), "NumFilesPerSnapshot");
  Gadget t;
  t.mass_table = std::vector<double>(7, 0.0);
  EXPECT_HAS(error_of(t), "/Header/MassTable has 7 entries");
  Gadget b;
  b.box = {-1.0};
  EXPECT_HAS(error_of(b), "/Header/BoxSize");
  Gadget b2;
  b2.box = {1.0, 2.0};
  EXPECT_HAS(error_of(b2), "/Header/BoxSize must have 1 or 3 entries");
}

TEST_F(BadFile, NotHdf5) {
  // No dataset can be named: the file is rejected before any is opened.
  const fs::path f = dir_ / "text.hdf5";
  std::ofstream(f) << "this is not an HDF5 file\n";
  const std::string m = input_error([&] { io::read_snapshot(f); });
  EXPECT_HAS(m, f.string());
  EXPECT_HAS(m, "not an HDF5 file");
  const fs::path e = dir_ / "empty.hdf5";
  std::ofstream(e).flush();
  EXPECT_HAS(input_error([&] { io::read_snapshot(e); }), e.string());
}

TEST_F(BadFile, Truncated) {
  // A valid snapshot cut to half its size: HDF5 refuses to open it (its end-of-file address lies
  // beyond the end), so the message names the file and the damage, not a dataset.
  const fs::path good = dir_ / "good.hdf5";
  io::write_snapshot(good, random_particles(2000, 6), io::WriteInfo{});
  ASSERT_NO_THROW(io::read_snapshot(good));
  const fs::path cut = dir_ / "cut.hdf5";
  fs::copy_file(good, cut);
  fs::resize_file(cut, fs::file_size(good) / 2);
  const std::string m = input_error([&] { io::read_snapshot(cut); });
  EXPECT_HAS(m, cut.string());
  EXPECT_HAS(m, "truncated");
  // The GADGET-4 file truncated likewise.
  const fs::path cut4 = dir_ / "cut4.hdf5";
  fs::copy_file(kGadgetSnap, cut4);
  fs::resize_file(cut4, fs::file_size(kGadgetSnap) / 2);
  EXPECT_HAS(input_error([&] { io::read_snapshot(cut4); }), cut4.string());
}

TEST_F(BadFile, MissingFileOrDirectory) {
  EXPECT_HAS(input_error([&] { io::read_snapshot(dir_ / "nope.hdf5"); }), "file not found");
  EXPECT_HAS(input_error([&] { io::read_snapshot(dir_); }), "is a directory");
}

// ---------------------------------------------------------------------------------------------
// Periodic box

TEST(Box, CheckInsideBox) {
  mz::Particles p;
  p.push_back(1, 11, 1.0, {0.0, 5.0, 9.999999}, {0, 0, 0});
  p.push_back(0, 12, 1.0, {10.0, 1.0, 2.0}, {0, 0, 0});  // exactly at L: wrapped to 0
  io::check_inside_box(p, {10, 10, 10}, "ics.hdf5");
  EXPECT_EQ(p.x[1], 0.0);
  EXPECT_EQ(p.z[0], 9.999999);

  auto outside = [](std::array<double, 3> pos, std::array<double, 3> box) {
    mz::Particles q;
    q.push_back(4, 77, 1.0, {1, 1, 1}, {0, 0, 0});
    q.push_back(4, 78, 1.0, pos, {0, 0, 0});
    return input_error([&] { io::check_inside_box(q, box, "ics.hdf5"); });
  };
  std::string m = outside({10.5, 1, 1}, {10, 10, 10});
  EXPECT_HAS(m, "ics.hdf5");
  EXPECT_HAS(m, "/PartType4/Coordinates");
  EXPECT_HAS(m, "ID 78");
  EXPECT_HAS(m, "x = 10.5");
  EXPECT_HAS(m, "outside the periodic box");
  EXPECT_HAS(outside({1, -1e-12, 1}, {10, 10, 10}), "y = ");
  EXPECT_HAS(outside({1, 1, 3.5}, {10, 10, 3}), "z = 3.5");  // non-cubic box: per-axis sizes
  EXPECT_HAS(outside({1, std::nan(""), 1}, {10, 10, 10}), "outside the periodic box");
  EXPECT_HAS(outside({1, 1, 10.000001}, {10, 10, 10}), "z = ");
}

// ---------------------------------------------------------------------------------------------
// Checkpoints

TEST(Checkpoint, Name) {
  EXPECT_EQ(io::checkpoint_name(42), "checkpoint_0000000042.hdf5");
  EXPECT_EQ(io::checkpoint_name(0), "checkpoint_0000000000.hdf5");
  EXPECT_EQ(io::checkpoint_name(12345678901ULL), "checkpoint_12345678901.hdf5");
}

TEST(Checkpoint, WriteThenReadIsBitExact) {
  const fs::path d = temp_dir("ckpt");
  const mz::Particles p = random_particles(777, 7);
  io::RunState s;
  s.step = (std::uint64_t{1} << 40) + 3;  // exact in double, which the reader converts through
  s.time = 0.1 + 0.2;
  s.next_output = 17;
  s.wall_s = 1234.5678;
  s.threads = 2;
  s.config_yaml = "time:\n  dt: 0.01\nics:\n  file: \"/a b/ic.hdf5\"\n";
  const fs::path f = d / io::checkpoint_name(s.step);
  io::write_checkpoint(f, p, s);
  EXPECT_EQ(listing(d), std::vector<std::string>{f.filename().string()});

  io::RunState r;
  const mz::Particles q = io::read_checkpoint(f, r);
  EXPECT_EQ(r.step, s.step);
  EXPECT_TRUE(same_bits(r.time, s.time));
  EXPECT_EQ(r.next_output, s.next_output);
  EXPECT_TRUE(same_bits(r.wall_s, s.wall_s));
  EXPECT_EQ(r.threads, s.threads);
  EXPECT_EQ(r.config_yaml, s.config_yaml);
  ASSERT_EQ(q.size(), p.size());
  // Same order as in memory (not regrouped by type), every array bit for bit.
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (auto m : {&mz::Particles::x, &mz::Particles::y, &mz::Particles::z, &mz::Particles::vx,
                   &mz::Particles::vy, &mz::Particles::vz, &mz::Particles::ax, &mz::Particles::ay,
                   &mz::Particles::az, &mz::Particles::pot, &mz::Particles::mass})
      ASSERT_TRUE(same_bits((q.*m)[i], (p.*m)[i])) << i;
    ASSERT_EQ(q.id[i], p.id[i]);
    ASSERT_EQ(q.type[i], p.type[i]);
  }
  fs::remove_all(d);
}

TEST(Checkpoint, RejectsOtherFilesAndDamage) {
  const fs::path d = temp_dir("ckpt_bad");
  io::RunState r;
  // A snapshot is not a checkpoint.
  io::write_snapshot(d / "snap.hdf5", random_particles(5, 8), io::WriteInfo{});
  std::string m = input_error([&] { io::read_checkpoint(d / "snap.hdf5", r); });
  EXPECT_HAS(m, (d / "snap.hdf5").string());
  EXPECT_HAS(m, "not a multizoom checkpoint");
  // A checkpoint whose /Particles/vx has the wrong length.
  const fs::path f = d / "c.hdf5";
  io::write_checkpoint(f, random_particles(6, 9), io::RunState{});
  {
    H5Id file(H5Fopen(f.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    ASSERT_GE(H5Ldelete(file, "/Particles/vx", H5P_DEFAULT), 0);
    H5Id g(H5Gopen2(file, "/Particles", H5P_DEFAULT), H5Gclose);
    const double v[5] = {1, 2, 3, 4, 5};
    h5_dataset(g, "vx", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v, {5});
  }
  m = input_error([&] { io::read_checkpoint(f, r); });
  EXPECT_HAS(m, f.string());
  EXPECT_HAS(m, "/Particles/vx");
  EXPECT_HAS(m, "length");
  // Missing dataset.
  {
    H5Id file(H5Fopen(f.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    ASSERT_GE(H5Ldelete(file, "/Particles/pot", H5P_DEFAULT), 0);
  }
  m = input_error([&] { io::read_checkpoint(f, r); });
  EXPECT_HAS(m, "/Particles");
  EXPECT_HAS(m, "'pot' is missing");
  // Truncated.
  const fs::path g = d / "g.hdf5";
  io::write_checkpoint(g, random_particles(3000, 10), io::RunState{});
  fs::resize_file(g, fs::file_size(g) / 2);
  EXPECT_HAS(input_error([&] { io::read_checkpoint(g, r); }), g.string());
  fs::remove_all(d);
}

TEST(Checkpoint, ResolvePicksTheNewest) {
  const fs::path d = temp_dir("resolve");
  const fs::path ck = d / "checkpoints";
  fs::create_directories(ck);
  for (std::uint64_t step : {10u, 200u, 9u, 1999u})
    std::ofstream(ck / io::checkpoint_name(step)) << "x";
  std::ofstream(ck / (io::checkpoint_name(5000) + ".tmp")) << "x";  // unfinished write: ignored
  std::ofstream(ck / "snapshot_9999.hdf5") << "x";                  // not a checkpoint
  std::ofstream(ck / "checkpoint_notes.txt") << "x";
  const fs::path newest = ck / io::checkpoint_name(1999);
  EXPECT_EQ(io::resolve_checkpoint(ck), newest);  // the checkpoints folder
  EXPECT_EQ(io::resolve_checkpoint(d), newest);   // the output folder holding it
  // A file is taken as given.
  EXPECT_EQ(io::resolve_checkpoint(ck / io::checkpoint_name(9)), ck / io::checkpoint_name(9));
  // Nothing there, or no such path.
  fs::create_directories(d / "empty");
  std::string m = input_error([&] { io::resolve_checkpoint(d / "empty"); });
  EXPECT_HAS(m, "no checkpoint_*.hdf5");
  m = input_error([&] { io::resolve_checkpoint(d / "nothing"); });
  EXPECT_HAS(m, (d / "nothing").string());
  fs::remove_all(d);
}
