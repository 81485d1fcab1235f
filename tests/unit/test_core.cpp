// Unit tests of multizoom_core: Morton keys, the SoA particle container, diagnostics, units and
// timers.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "multizoom/core/error.hpp"
#include "multizoom/core/morton.hpp"
#include "multizoom/core/particles.hpp"
#include "multizoom/core/timers.hpp"
#include "multizoom/core/units.hpp"
#include "multizoom/core/version.hpp"

namespace mz = multizoom;

namespace {

constexpr std::uint32_t kMax21 = (1u << 21) - 1;

// Independent reference: interleave bit by bit (bit b of x goes to bit 3b, y to 3b+1, z to 3b+2).
std::uint64_t naive_morton(std::uint32_t ix, std::uint32_t iy, std::uint32_t iz) {
  std::uint64_t key = 0;
  for (int b = 0; b < 21; ++b) {
    key |= static_cast<std::uint64_t>((ix >> b) & 1u) << (3 * b);
    key |= static_cast<std::uint64_t>((iy >> b) & 1u) << (3 * b + 1);
    key |= static_cast<std::uint64_t>((iz >> b) & 1u) << (3 * b + 2);
  }
  return key;
}

// Bitwise equality of doubles (distinguishes -0.0 from 0.0, which == does not).
bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Morton keys

TEST(Morton, EncodeMatchesBitByBitReference) {
  std::mt19937_64 rng(12345);
  std::uniform_int_distribution<std::uint32_t> d(0, kMax21);
  for (int i = 0; i < 20000; ++i) {
    const std::uint32_t x = d(rng), y = d(rng), z = d(rng);
    ASSERT_EQ(mz::morton_encode(x, y, z), naive_morton(x, y, z)) << x << " " << y << " " << z;
  }
  // Single bits in each position of each axis.
  for (int b = 0; b < 21; ++b) {
    EXPECT_EQ(mz::morton_encode(1u << b, 0, 0), std::uint64_t{1} << (3 * b));
    EXPECT_EQ(mz::morton_encode(0, 1u << b, 0), std::uint64_t{1} << (3 * b + 1));
    EXPECT_EQ(mz::morton_encode(0, 0, 1u << b), std::uint64_t{1} << (3 * b + 2));
  }
  EXPECT_EQ(mz::morton_encode(0, 0, 0), 0u);
  EXPECT_EQ(mz::morton_encode(kMax21, kMax21, kMax21), (std::uint64_t{1} << 63) - 1);
}

TEST(Morton, HighBitsAboveTwentyOneAreIgnored) {
  // Documented: only the low 21 bits of each coordinate are used.
  EXPECT_EQ(mz::morton_encode(kMax21 + 1 + 5, 7, 9), mz::morton_encode(5, 7, 9));
  EXPECT_EQ(mz::morton_encode(0xffffffffu, 0, 0), mz::morton_encode(kMax21, 0, 0));
}

TEST(Morton, DecodeInvertsEncode) {
  std::mt19937_64 rng(777);
  std::uniform_int_distribution<std::uint32_t> d(0, kMax21);
  for (int i = 0; i < 20000; ++i) {
    const std::uint32_t x = d(rng), y = d(rng), z = d(rng);
    const auto back = mz::morton_decode(mz::morton_encode(x, y, z));
    ASSERT_EQ(back[0], x);
    ASSERT_EQ(back[1], y);
    ASSERT_EQ(back[2], z);
  }
  for (std::uint32_t v : {0u, 1u, kMax21, kMax21 - 1, 1u << 20}) {
    const auto back = mz::morton_decode(mz::morton_encode(v, kMax21 - v, v / 2));
    EXPECT_EQ(back[0], v);
    EXPECT_EQ(back[1], kMax21 - v);
    EXPECT_EQ(back[2], v / 2);
  }
  // And encode inverts decode for any 63-bit key.
  std::uniform_int_distribution<std::uint64_t> dk(0, (std::uint64_t{1} << 63) - 1);
  for (int i = 0; i < 5000; ++i) {
    const std::uint64_t k = dk(rng);
    const auto c = mz::morton_decode(k);
    ASSERT_EQ(mz::morton_encode(c[0], c[1], c[2]), k);
  }
}

TEST(Morton, OrderIsMonotoneAndHierarchical) {
  std::mt19937_64 rng(4242);
  std::uniform_int_distribution<std::uint32_t> d(0, kMax21);
  for (int i = 0; i < 5000; ++i) {
    const std::uint32_t x = d(rng), y = d(rng), z = d(rng);
    // Monotone: moving one cell up along any axis never lowers the key.
    const std::uint64_t k = mz::morton_encode(x, y, z);
    if (x < kMax21) {
      ASSERT_GT(mz::morton_encode(x + 1, y, z), k);
    }
    if (y < kMax21) {
      ASSERT_GT(mz::morton_encode(x, y + 1, z), k);
    }
    if (z < kMax21) {
      ASSERT_GT(mz::morton_encode(x, y, z + 1), k);
    }
    // Hierarchical: the top 3l bits are the key of the level-l cell holding the point, so that
    // a contiguous key range is an octree node (what the tree builds on).
    for (int level = 1; level <= 21; level += 4) {
      const int shift = 21 - level;
      ASSERT_EQ(k >> (3 * shift), mz::morton_encode(x >> shift, y >> shift, z >> shift));
    }
  }
  // The eight octants of the unit cube come in the order x fastest, then y, then z.
  const std::uint32_t h = 1u << 20;
  std::vector<std::uint64_t> oct;
  for (std::uint32_t oz : {0u, h})
    for (std::uint32_t oy : {0u, h})
      for (std::uint32_t ox : {0u, h}) oct.push_back(mz::morton_encode(ox, oy, oz));
  EXPECT_TRUE(std::is_sorted(oct.begin(), oct.end()));
  EXPECT_EQ(oct[1] >> 60, 1u);
  EXPECT_EQ(oct[7] >> 60, 7u);
}

TEST(Morton, KeysOfParticlesUseCellsOfTheCube) {
  // Positions at cell centres of a cube of side 8 at lo = (-4, -4, -4): cell index = (x - lo) / h.
  const double size = 8.0, h = size / 2097152.0;
  mz::Particles p;
  const std::uint32_t cells[][3] = {{0, 0, 0}, {1, 2, 3}, {kMax21, 0, 17}, {123456, 654321, 1}};
  for (const auto& c : cells)
    p.push_back(1, 1, 1.0, {-4 + (c[0] + 0.5) * h, -4 + (c[1] + 0.5) * h, -4 + (c[2] + 0.5) * h},
                {0, 0, 0});
  // Outside the cube: clamped to the boundary cells.
  p.push_back(1, 2, 1.0, {-100, 100, -4}, {0, 0, 0});
  const auto keys = mz::morton_keys(p, {-4, -4, -4}, size);
  ASSERT_EQ(keys.size(), p.size());
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_EQ(keys[i], mz::morton_encode(cells[i][0], cells[i][1], cells[i][2])) << i;
  EXPECT_EQ(keys[4], mz::morton_encode(0, kMax21, 0));
}

TEST(Morton, ReorderSortsByKeyStablyAndReturnsThePermutation) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  mz::Particles p;
  for (std::uint64_t i = 0; i < 2000; ++i)
    p.push_back(1, i, u(rng), {u(rng), u(rng), u(rng)}, {u(rng), 0, 0});
  // Duplicates of the same position: stable sort keeps their original relative order.
  for (std::uint64_t i = 2000; i < 2010; ++i) p.push_back(1, i, 1.0, {0.5, 0.5, 0.5}, {0, 0, 0});
  const mz::Particles before = p;
  const auto perm = mz::morton_reorder(p, {0, 0, 0}, 1.0);
  ASSERT_EQ(perm.size(), before.size());
  std::vector<std::size_t> sorted = perm;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], i);  // a permutation
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_EQ(p.id[i], before.id[perm[i]]);
    ASSERT_TRUE(same_bits(p.x[i], before.x[perm[i]]));
    ASSERT_TRUE(same_bits(p.vx[i], before.vx[perm[i]]));
    ASSERT_TRUE(same_bits(p.mass[i], before.mass[perm[i]]));
  }
  const auto keys = mz::morton_keys(p, {0, 0, 0}, 1.0);
  EXPECT_TRUE(std::is_sorted(keys.begin(), keys.end()));
  std::vector<std::uint64_t> dup_ids;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.x[i] == 0.5 && p.y[i] == 0.5 && p.z[i] == 0.5) dup_ids.push_back(p.id[i]);
  ASSERT_EQ(dup_ids.size(), 10u);
  EXPECT_TRUE(std::is_sorted(dup_ids.begin(), dup_ids.end()));
}

// ---------------------------------------------------------------------------------------------
// Particles

namespace {
// Five particles with every array holding distinct, recognisable values.
mz::Particles five() {
  mz::Particles p;
  p.resize(5);
  for (std::size_t i = 0; i < 5; ++i) {
    const double b = 100.0 * static_cast<double>(i);
    p.x[i] = b + 1;
    p.y[i] = b + 2;
    p.z[i] = b + 3;
    p.vx[i] = b + 4;
    p.vy[i] = b + 5;
    p.vz[i] = b + 6;
    p.ax[i] = b + 7;
    p.ay[i] = b + 8;
    p.az[i] = b + 9;
    p.pot[i] = b + 10;
    p.mass[i] = b + 11;
    p.id[i] = 1000 + i;
    p.type[i] = static_cast<std::uint8_t>(i % 3);
  }
  return p;
}
}  // namespace

TEST(Particles, PermuteMovesEveryArray) {
  const mz::Particles old = five();
  mz::Particles p = old;
  const std::vector<std::size_t> perm = {3, 0, 4, 1, 2};
  p.permute(perm);
  ASSERT_EQ(p.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    const std::size_t j = perm[i];
    EXPECT_EQ(p.x[i], old.x[j]);
    EXPECT_EQ(p.y[i], old.y[j]);
    EXPECT_EQ(p.z[i], old.z[j]);
    EXPECT_EQ(p.vx[i], old.vx[j]);
    EXPECT_EQ(p.vy[i], old.vy[j]);
    EXPECT_EQ(p.vz[i], old.vz[j]);
    EXPECT_EQ(p.ax[i], old.ax[j]);
    EXPECT_EQ(p.ay[i], old.ay[j]);
    EXPECT_EQ(p.az[i], old.az[j]);
    EXPECT_EQ(p.pot[i], old.pot[j]);
    EXPECT_EQ(p.mass[i], old.mass[j]);
    EXPECT_EQ(p.id[i], old.id[j]);
    EXPECT_EQ(p.type[i], old.type[j]);
  }
  // The identity leaves everything as is; the inverse permutation restores the original.
  std::vector<std::size_t> inv(5);
  for (std::size_t i = 0; i < 5; ++i) inv[perm[i]] = i;
  p.permute(inv);
  EXPECT_EQ(p.x, old.x);
  EXPECT_EQ(p.pot, old.pot);
  EXPECT_EQ(p.id, old.id);
  EXPECT_EQ(p.type, old.type);
  std::vector<std::size_t> id(5);
  std::iota(id.begin(), id.end(), std::size_t{0});
  p.permute(id);
  EXPECT_EQ(p.mass, old.mass);
}

TEST(Particles, ResizePushBackAndCountByType) {
  mz::Particles p;
  EXPECT_EQ(p.size(), 0u);
  p.push_back(0, 7, 2.5, {1, 2, 3}, {4, 5, 6});
  p.push_back(4, 8, 1.5, {-1, -2, -3}, {-4, -5, -6});
  p.push_back(1, 9, 0.5, {0, 0, 0}, {0, 0, 0});
  p.push_back(1, 10, 0.5, {0, 0, 0}, {0, 0, 0});
  ASSERT_EQ(p.size(), 4u);
  for (const auto* v :
       {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.ax, &p.ay, &p.az, &p.pot, &p.mass})
    EXPECT_EQ(v->size(), 4u);
  EXPECT_EQ(p.id.size(), 4u);
  EXPECT_EQ(p.type.size(), 4u);
  EXPECT_EQ(p.z[1], -3.0);
  EXPECT_EQ(p.vy[0], 5.0);
  EXPECT_EQ(p.ax[0], 0.0);
  EXPECT_EQ(p.pot[1], 0.0);
  const auto c = p.count_by_type();
  EXPECT_EQ(c[0], 1u);
  EXPECT_EQ(c[1], 2u);
  EXPECT_EQ(c[2], 0u);
  EXPECT_EQ(c[4], 1u);
  p.resize(6);
  EXPECT_EQ(p.size(), 6u);
  EXPECT_EQ(p.mass[5], 0.0);
  EXPECT_EQ(p.id[5], 0u);
  EXPECT_EQ(p.mass[0], 2.5);  // existing entries kept
  p.resize(1);
  EXPECT_EQ(p.size(), 1u);
  EXPECT_EQ(p.vz.size(), 1u);
}

TEST(Particles, DiagnosticsMatchHandComputation) {
  // m = 1, 2, 3; v = (1,0,0), (0,2,0), (1,2,2) (|v| = 1, 2, 3); phi = -1, -2, -0.5.
  //   E_kin = 1/2 (1*1 + 2*4 + 3*9) = 18
  //   E_pot = 1/2 (1*(-1) + 2*(-2) + 3*(-0.5)) = -3.25
  //   p     = (1 + 3, 4 + 6, 6) = (4, 10, 6)
  //   sum m|v| = 1 + 4 + 9 = 14
  // Every partial sum is a small dyadic rational, exact in double whatever the summation order
  // (the OpenMP reduction order depends on the thread count), so the comparison is exact.
  mz::Particles p;
  p.push_back(1, 1, 1.0, {0, 0, 0}, {1, 0, 0});
  p.push_back(1, 2, 2.0, {1, 0, 0}, {0, 2, 0});
  p.push_back(1, 3, 3.0, {0, 1, 0}, {1, 2, 2});
  p.pot = {-1.0, -2.0, -0.5};
  const mz::Diagnostics d = mz::diagnostics(p);
  EXPECT_EQ(d.e_kin, 18.0);
  EXPECT_EQ(d.e_pot, -3.25);
  EXPECT_EQ(d.e_therm, 0.0);
  EXPECT_EQ(d.e_total(), 14.75);
  EXPECT_EQ(d.momentum[0], 4.0);
  EXPECT_EQ(d.momentum[1], 10.0);
  EXPECT_EQ(d.momentum[2], 6.0);
  EXPECT_EQ(d.abs_momentum, 14.0);
}

TEST(Particles, DiagnosticsOfManyParticlesMatchSerialSum) {
  // Reference: a plain serial sum in long double. Tolerance 1e-13 relative: the OpenMP reduction
  // reorders a sum of 10^4 positive (E_kin, sum m|v|) terms, whose rounding error is bounded by
  // about N * 2^-53 ~ 1e-12 in the worst case and ~sqrt(N) 2^-53 ~ 1e-14 typically.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  mz::Particles p;
  for (std::uint64_t i = 0; i < 10000; ++i) {
    p.push_back(1, i, 1.0 + u(rng) * 0.5, {0, 0, 0}, {u(rng), u(rng), u(rng)});
    p.pot[i] = -1.0 - 0.5 * u(rng);
  }
  long double ek = 0, ep = 0, px = 0, pabs = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const long double v2 = static_cast<long double>(p.vx[i]) * p.vx[i] +
                           static_cast<long double>(p.vy[i]) * p.vy[i] +
                           static_cast<long double>(p.vz[i]) * p.vz[i];
    ek += 0.5L * p.mass[i] * v2;
    ep += 0.5L * p.mass[i] * p.pot[i];
    px += static_cast<long double>(p.mass[i]) * p.vx[i];
    pabs += p.mass[i] * std::sqrt(v2);
  }
  const mz::Diagnostics d = mz::diagnostics(p);
  EXPECT_NEAR(d.e_kin, static_cast<double>(ek), 1e-13 * static_cast<double>(ek));
  EXPECT_NEAR(d.e_pot, static_cast<double>(ep), 1e-13 * std::abs(static_cast<double>(ep)));
  EXPECT_NEAR(d.abs_momentum, static_cast<double>(pabs), 1e-13 * static_cast<double>(pabs));
  // p_x is a sum of terms of both signs: compare relative to the scale sum m|v|.
  EXPECT_NEAR(d.momentum[0], static_cast<double>(px), 1e-13 * static_cast<double>(pabs));
}

// ---------------------------------------------------------------------------------------------
// Units

TEST(Units, FromCgsDerivesGForKpcMsunKms) {
  const double kpc = 3.085678e21, msun = 1.989e33;
  const mz::Units u = mz::Units::from_cgs(kpc, 1e10 * msun, 1e5);
  EXPECT_TRUE(u.physical);
  // Hand computation: G = G_cgs M T^2 / L^3 with T = L / V, i.e. G_cgs M / (L V^2)
  //   = 6.67430e-8 * 1.989e43 / (3.085678e21 * 1e10) = 43021.93 (CODATA 2018 G, which the code
  //   uses). GADGET's familiar 43007.1 comes from its older G_cgs = 6.672e-8; both are checked,
  //   the latter through the ratio of the two G_cgs values. Tolerance 1e-6 relative: the inputs
  //   are given to 7 digits and the arithmetic is a handful of roundings (~1e-15).
  EXPECT_NEAR(u.G, 43021.93, 1e-6 * 43021.93);
  EXPECT_NEAR(u.G / 43007.1, mz::kGravityCgs / 6.672e-8, 1e-6);
  EXPECT_NEAR(u.G, mz::kGravityCgs * 1e10 * msun / (kpc * 1e10), 1e-14 * u.G);
  // Time unit: kpc / (km/s) = 3.0857e16 s = 0.978 Gyr.
  EXPECT_NEAR(u.time_in_s(), kpc / 1e5, 1e-15 * u.time_in_s());
  EXPECT_NEAR(u.time_in_s() / (3.15576e16), 0.9778, 1e-4);
  EXPECT_EQ(u.length_in_cm, kpc);
  EXPECT_EQ(u.mass_in_g, 1e10 * msun);
  EXPECT_EQ(u.velocity_in_cm_per_s, 1e5);
}

TEST(Units, CgsUnitsGiveTheCgsG) {
  // With the cgs system itself as internal units, G is G_cgs up to rounding.
  const mz::Units u = mz::Units::from_cgs(1.0, 1.0, 1.0);
  EXPECT_DOUBLE_EQ(u.G, mz::kGravityCgs);
  EXPECT_EQ(u.time_in_s(), 1.0);
}

TEST(Units, Idealised) {
  const mz::Units u = mz::Units::idealised(2.5);
  EXPECT_FALSE(u.physical);
  EXPECT_EQ(u.G, 2.5);
  EXPECT_EQ(u.length_in_cm, 1.0);
  EXPECT_EQ(u.time_in_s(), 1.0);
  EXPECT_NE(u.describe().find("idealised"), std::string::npos);
  EXPECT_NE(u.describe().find("2.5"), std::string::npos);
  const mz::Units d;  // default: idealised G = 1
  EXPECT_FALSE(d.physical);
  EXPECT_EQ(d.G, 1.0);
  EXPECT_NE(mz::Units::from_cgs(3.085678e21, 1.989e43, 1e5).describe().find("G = 43021.93"),
            std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// Timers, version, errors

TEST(Timers, AccumulateInFirstUseOrder) {
  mz::PhaseTimers t;
  t.add("gravity", 1.5);
  t.add("io", 0.25);
  t.add("gravity", 0.5);
  EXPECT_EQ(t.seconds("gravity"), 2.0);
  EXPECT_EQ(t.seconds("io"), 0.25);
  EXPECT_EQ(t.seconds("unknown"), 0.0);
  ASSERT_EQ(t.phases().size(), 2u);
  EXPECT_EQ(t.phases()[0].first, "gravity");
  EXPECT_EQ(t.phases()[1].first, "io");
  const std::string table = t.table(4.0);
  EXPECT_NE(table.find("gravity"), std::string::npos);
  EXPECT_NE(table.find("50.0%"), std::string::npos);  // 2 of 4 s
  EXPECT_NE(table.find("other"), std::string::npos);
  EXPECT_NE(table.find("peak memory"), std::string::npos);
}

TEST(Timers, ScopedPhaseAddsItsLifetime) {
  mz::PhaseTimers t;
  const double w0 = mz::wall_seconds();
  {
    mz::ScopedPhase s(t, "work");
    volatile double x = 0;
    for (int i = 0; i < 100000; ++i) x = x + 1.0;
  }
  const double w1 = mz::wall_seconds();
  EXPECT_GE(t.seconds("work"), 0.0);
  EXPECT_LE(t.seconds("work"), w1 - w0 + 1e-9);
  EXPECT_GT(mz::peak_memory_bytes(), 0u);
}

TEST(Version, NamesVersionAndRevision) {
  const std::string v = mz::code_version();
  EXPECT_EQ(v.rfind("0.", 0), 0u) << v;
  EXPECT_NE(v.find("(git "), std::string::npos) << v;
}

TEST(Errors, AreRuntimeErrorsWithTheMessage) {
  try {
    throw mz::InputError("file.yaml: time.dt: bad");
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "file.yaml: time.dt: bad");
  }
  EXPECT_THROW(throw mz::RunError("x"), std::runtime_error);
}
