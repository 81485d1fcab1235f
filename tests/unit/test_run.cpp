// Unit tests of multizoom_run: the fixed-step time grid (exact output times, snapping,
// restart-invariant step sequences), timeline.csv, and short runs of the KDK leapfrog: a circular
// two-body orbit against Kepler and a restarted run against an unbroken one.
#include <gtest/gtest.h>
#include <omp.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "multizoom/core/error.hpp"
#include "multizoom/core/particles.hpp"
#include "multizoom/io/checkpoint.hpp"
#include "multizoom/io/snapshot.hpp"
#include "multizoom/run/run.hpp"
#include "multizoom/run/run_config.hpp"
#include "multizoom/run/stepping.hpp"
#include "multizoom/run/timeline.hpp"

namespace mz = multizoom;
namespace lf = multizoom::run;
namespace fs = std::filesystem;

namespace {

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!same_bits(a[i], b[i])) return false;
  return true;
}

// Every stop of a run from t0 until the grid says finished.
std::vector<double> stops(const lf::TimeGrid& g, double t0) {
  std::vector<double> s;
  double t = t0;
  while (!g.finished(t)) {
    const double next = g.next_stop(t);
    EXPECT_GT(next, t) << "no progress at t = " << t;
    if (!(next > t) || s.size() > 1000000) break;
    t = next;
    s.push_back(t);
  }
  return s;
}

// A double as text that reads back to the same double.
std::string num(double v) {
  std::ostringstream o;
  o << std::setprecision(17) << v;
  return o.str();
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::path(testing::TempDir()) /
                     ("multizoom_test_run_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// TimeGrid

TEST(TimeGrid, PlainGridPointsAreBeginPlusKdt) {
  const lf::TimeGrid g{0.0, 0.1, 1.0, {}};
  const auto s = stops(g, 0.0);
  ASSERT_EQ(s.size(), 10u);
  for (std::size_t k = 0; k < s.size(); ++k)
    EXPECT_TRUE(same_bits(s[k], 0.0 + static_cast<double>(k + 1) * 0.1)) << k << ": " << s[k];
  EXPECT_TRUE(g.finished(s.back()));
  // With a non-zero begin the grid is begin + k dt, not k dt shifted.
  const lf::TimeGrid h{0.1, 0.002, 0.2, {}};
  const auto sh = stops(h, 0.1);
  ASSERT_EQ(sh.size(), 50u);
  for (std::size_t k = 0; k < sh.size(); ++k)
    ASSERT_TRUE(same_bits(sh[k], 0.1 + static_cast<double>(k + 1) * 0.002)) << k;
  // Negative times.
  const lf::TimeGrid n{-1.0, 0.25, 0.0, {}};
  EXPECT_EQ(stops(n, -1.0), (std::vector<double>{-0.75, -0.5, -0.25, 0.0}));
}

TEST(TimeGrid, GridPointsAreNotAccumulated) {
  // The same run done by accumulating t += dt ends up on different doubles: this is what makes the
  // test below meaningful (a grid built by accumulation would fail it).
  const double dt = 0.002;
  double acc = 0.0;
  int differ = 0;
  for (int k = 1; k <= 500; ++k) {
    acc += dt;
    if (!same_bits(acc, static_cast<double>(k) * dt)) ++differ;
  }
  EXPECT_GT(differ, 100);
  const lf::TimeGrid g{0.0, dt, 1.0, {}};
  const auto s = stops(g, 0.0);
  ASSERT_EQ(s.size(), 500u);
  for (std::size_t k = 0; k < s.size(); ++k)
    ASSERT_TRUE(same_bits(s[k], static_cast<double>(k + 1) * dt)) << k;
}

TEST(TimeGrid, StoppedAndContinuedRunTakesTheSameSteps) {
  // Unbroken 0 -> 1 versus a run 0 -> 0.5 continued to 1 from wherever the first one stopped
  // (same begin and dt, as a restart has): the stop times must be identical, bit for bit.
  const double dt = 0.002;
  const lf::TimeGrid whole{0.0, dt, 1.0, {}};
  const lf::TimeGrid first{0.0, dt, 0.5, {}};
  const auto s = stops(whole, 0.0);
  const auto a = stops(first, 0.0);
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(same_bits(a.back(), 250 * dt));  // 0.5 snapped to the grid point
  const auto b = stops(whole, a.back());
  std::vector<double> joined = a;
  joined.insert(joined.end(), b.begin(), b.end());
  ASSERT_EQ(joined.size(), s.size());
  EXPECT_TRUE(same_bits(joined, s));

  // Also when the break is at an output time between grid points (0.5003): the unbroken run
  // stops there for the snapshot, the broken one ends there and continues.
  const lf::TimeGrid whole_o{0.0, dt, 1.0, {0.5003}};
  const lf::TimeGrid first_o{0.0, dt, 0.5003, {0.5003}};
  const auto so = stops(whole_o, 0.0);
  const auto ao = stops(first_o, 0.0);
  ASSERT_EQ(ao.back(), 0.5003);
  const auto bo = stops(whole_o, ao.back());
  std::vector<double> jo = ao;
  jo.insert(jo.end(), bo.begin(), bo.end());
  EXPECT_TRUE(same_bits(jo, so));
  ASSERT_EQ(so.size(), 501u);  // one extra (split) step
  // After the output the grid resumes at 251 dt, not 0.5003 + dt.
  EXPECT_TRUE(same_bits(so[251], 251 * dt));
}

TEST(TimeGrid, OutputsBetweenGridPointsAreHitExactly) {
  const lf::TimeGrid g{0.0, 0.1, 1.0, {0.25, 0.5, 0.7}};
  // 0.7 is within tol of the grid point 7 * 0.1 = 0.7000000000000001 but not equal to it.
  ASSERT_NE(0.7, 7 * 0.1);
  const auto s = stops(g, 0.0);
  const std::vector<double> want = {0.1,     0.2,     0.25,    3 * 0.1, 4 * 0.1, 5 * 0.1,
                                    6 * 0.1, 7 * 0.1, 8 * 0.1, 9 * 0.1, 10 * 0.1};
  ASSERT_EQ(s.size(), want.size());
  EXPECT_TRUE(same_bits(s, want));
  // Outputs become due exactly at those stops.
  EXPECT_EQ(g.next_output(0.2), 0u);
  EXPECT_FALSE(g.output_due(0, 0.2));
  EXPECT_TRUE(g.output_due(0, 0.25));
  EXPECT_EQ(g.next_output(0.25), 1u);
  EXPECT_TRUE(g.output_due(1, 5 * 0.1));
  EXPECT_FALSE(g.output_due(2, 6 * 0.1));
  EXPECT_TRUE(g.output_due(2, 7 * 0.1));  // the snapped grid point counts as the output time
  EXPECT_EQ(g.next_output(7 * 0.1), 3u);
  EXPECT_FALSE(g.output_due(3, 1.0));  // no fourth output
}

TEST(TimeGrid, TargetsWithinToleranceSnapToTheGrid) {
  const double dt = 0.1, tol = 1e-9 * dt;
  const lf::TimeGrid probe{0.0, dt, 1.0, {}};
  EXPECT_EQ(probe.tol(), tol);
  // Just below and just above the grid point 3 dt, within tol: the stop is the grid point itself.
  for (double out : {3 * dt - 0.5 * tol, 3 * dt + 0.5 * tol}) {
    const lf::TimeGrid g{0.0, dt, 1.0, {out}};
    EXPECT_TRUE(same_bits(g.next_stop(2 * dt), 3 * dt)) << out;
    EXPECT_TRUE(g.output_due(0, 3 * dt)) << out;
    EXPECT_TRUE(same_bits(g.next_stop(3 * dt), 4 * dt)) << out;
  }
  // Outside tol: the output time itself.
  const double off = 3 * dt - 5 * tol;
  const lf::TimeGrid g{0.0, dt, 1.0, {off}};
  EXPECT_TRUE(same_bits(g.next_stop(2 * dt), off));
  // The end time snaps the same way.
  const lf::TimeGrid e{0.0, dt, 0.5 + 0.3 * tol, {}};
  EXPECT_TRUE(same_bits(stops(e, 0.0).back(), 5 * dt));
}

TEST(TimeGrid, EndBetweenGridPoints) {
  const lf::TimeGrid g{0.0, 0.1, 0.95, {}};
  const auto s = stops(g, 0.0);
  ASSERT_EQ(s.size(), 10u);
  EXPECT_TRUE(same_bits(s[8], 9 * 0.1));
  EXPECT_EQ(s[9], 0.95);
  EXPECT_TRUE(g.finished(0.95));
  EXPECT_FALSE(g.finished(9 * 0.1));
  EXPECT_TRUE(g.finished(0.95 - 0.5 * g.tol()));
  EXPECT_FALSE(g.finished(0.95 - 2 * g.tol()));
}

TEST(TimeGrid, GridIndexToleratesRoundingBelowAGridPoint) {
  const lf::TimeGrid g{0.0, 0.1, 1.0, {}};
  EXPECT_EQ(g.grid_index(0.0), 0);
  EXPECT_EQ(g.grid_index(0.25), 2);
  EXPECT_EQ(g.grid_index(3 * 0.1), 3);
  EXPECT_EQ(g.grid_index(3 * 0.1 - 1e-13), 3);  // within 1e-9 dt: that grid point
  EXPECT_EQ(g.grid_index(3 * 0.1 - 1e-6), 2);
  // From a time a hair below a grid point the next stop is the following grid point (no tiny step).
  EXPECT_TRUE(same_bits(g.next_stop(3 * 0.1 - 1e-13), 4 * 0.1));
  // An output at the current time is not a future stop.
  const lf::TimeGrid o{0.0, 0.1, 1.0, {0.0, 0.35}};
  EXPECT_TRUE(o.output_due(0, 0.0));
  EXPECT_TRUE(same_bits(o.next_stop(0.0), 0.1));
  EXPECT_EQ(o.next_output(0.0), 1u);
}

TEST(TimeGrid, StepsLeft) {
  const lf::TimeGrid g{0.0, 0.1, 1.0, {}};
  EXPECT_EQ(g.steps_left(0.0), 10);
  EXPECT_EQ(g.steps_left(0.5), 5);
  EXPECT_EQ(g.steps_left(3 * 0.1), 7);
  EXPECT_EQ(g.steps_left(0.95), 1);
  EXPECT_EQ(g.steps_left(1.0), 0);
  EXPECT_EQ(g.steps_left(1.5), 0);
  EXPECT_EQ((lf::TimeGrid{0.0, 0.1, 0.95, {}}).steps_left(0.0), 10);
  // Without outputs the estimate is exact: it equals the number of stops actually taken.
  for (double dt : {0.002, 0.3, 0.07, 1.0 / 3.0}) {
    const lf::TimeGrid h{0.0, dt, 1.0, {}};
    EXPECT_EQ(static_cast<std::size_t>(h.steps_left(0.0)), stops(h, 0.0).size()) << dt;
  }
}

// ---------------------------------------------------------------------------------------------
// timeline.csv

namespace {
std::vector<std::string> lines(const fs::path& f) {
  std::ifstream in(f);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}
std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string c; std::getline(ss, c, ',');) out.push_back(c);
  return out;
}
}  // namespace

TEST(Timeline, RowsRoundTripAndRestartKeepsEarlierRows) {
  const fs::path d = temp_dir("timeline");
  const fs::path f = d / "timeline.csv";
  mz::Diagnostics diag;
  diag.e_kin = 0.1 + 0.2;  // 0.30000000000000004: needs 17 digits
  diag.e_pot = -1.0 / 3.0;
  diag.momentum = {1e-300, -2.5, 0.0};
  diag.abs_momentum = 7.0;
  {
    lf::Timeline t(f, -1);
    for (std::uint64_t step = 0; step < 5; ++step)
      t.row(step, 0.1 * step, 0.1, diag, 1.5, 0.25 * step);
  }
  auto l = lines(f);
  ASSERT_EQ(l.size(), 6u);
  EXPECT_EQ(l[0],
            "step,time,dt,E_kin,E_pot,E_therm,E_total,p_x,p_y,p_z,wall_s,sum_m_abs_v,E_clamp");
  const auto c = split(l[3]);
  ASSERT_EQ(c.size(), 13u);
  EXPECT_EQ(c[0], "2");
  EXPECT_TRUE(same_bits(std::stod(c[1]), 0.1 * 2));
  EXPECT_TRUE(same_bits(std::stod(c[3]), diag.e_kin));
  EXPECT_TRUE(same_bits(std::stod(c[4]), diag.e_pot));
  EXPECT_TRUE(same_bits(std::stod(c[6]), diag.e_total()));
  EXPECT_TRUE(same_bits(std::stod(c[7]), 1e-300));
  EXPECT_TRUE(same_bits(std::stod(c[11]), 7.0));
  EXPECT_TRUE(same_bits(std::stod(c[12]), 0.5));
  // Restart after step 2: rows 0..2 kept, later ones dropped, new rows appended.
  {
    lf::Timeline t(f, 2);
    t.row(3, 0.3, 0.1, diag, 2.0, 0.0);
  }
  l = lines(f);
  ASSERT_EQ(l.size(), 5u);
  EXPECT_EQ(split(l[3])[0], "2");
  EXPECT_EQ(split(l[4])[0], "3");
  EXPECT_EQ(split(l[4])[10], "2.000000");
  EXPECT_THROW(lf::Timeline(d / "no" / "dir.csv", -1), mz::RunError);
  fs::remove_all(d);
}

// ---------------------------------------------------------------------------------------------
// Short runs

namespace {

// A circular binary: masses m1, m2 at separation d about the origin, G = 1, in the x-y plane.
mz::Particles binary(double m1, double m2, double d) {
  const double M = m1 + m2, v = std::sqrt(M / d);  // relative speed of a circular orbit
  mz::Particles p;
  p.push_back(1, 1, m1, {d * m2 / M, 0, 0}, {0, v * m2 / M, 0});
  p.push_back(1, 2, m2, {-d * m1 / M, 0, 0}, {0, -v * m1 / M, 0});
  return p;
}

// The leapfrog is tested with the reference solver (direct summation), so that force errors do
// not blur the integrator's own; a schema without a solver choice has only direct summation.
bool schema_has_gravity_method() {
  for (const auto& sec : lf::run_schema().sections)
    if (sec.name == "gravity")
      for (const auto& k : sec.keys)
        if (k.name == "method") return true;
  return false;
}

lf::RunConfig config(const fs::path& dir, std::vector<std::string> overrides) {
  YAML::Node root =
      YAML::Load("ics: {file: ic.hdf5}\ntime: {end: 1, dt: 0.1}\ngravity: {softening: 0}\n");
  if (schema_has_gravity_method()) overrides.insert(overrides.begin(), "gravity.method=direct");
  return lf::parse_run_config(root, (dir / "run.yaml").string(), dir, overrides);
}

std::vector<std::vector<double>> timeline_numbers(const fs::path& f) {
  std::vector<std::vector<double>> rows;
  const auto l = lines(f);
  for (std::size_t i = 1; i < l.size(); ++i) {
    std::vector<double> r;
    for (const auto& c : split(l[i])) r.push_back(std::stod(c));
    rows.push_back(r);
  }
  return rows;
}

// Runs with one OpenMP thread (N is tiny: more threads only add barrier costs, which on a loaded
// machine dominate) and restores the previous setting.
class Run : public testing::Test {
 protected:
  void SetUp() override {
    threads_ = omp_get_max_threads();
    omp_set_num_threads(1);
  }
  void TearDown() override { omp_set_num_threads(threads_); }
  int threads_ = 1;
};

struct KeplerResult {
  double pos_err = 0;     // largest distance from the exact Kepler position at the end
  double energy_err = 0;  // largest |E(t) - E(0)| / |E(0)| over the run
  double momentum = 0;    // largest |p| / sum m|v| over the run
  double e0 = 0;          // initial energy
};

// One period of a circular binary (masses 0.3 and 0.7, separation 1, G = 1: omega = 1, T = 2 pi)
// in `steps` steps.
KeplerResult kepler(const fs::path& d, int steps) {
  const mz::Particles p0 = binary(0.3, 0.7, 1.0);
  const fs::path ic = d / "ic.hdf5";
  if (!fs::exists(ic)) mz::io::write_snapshot(ic, p0, mz::io::WriteInfo{});
  const double T = 2 * std::numbers::pi;
  const auto c = config(d, {"time.end=" + num(T), "time.dt=" + num(T / steps),
                            "output.dir=out" + std::to_string(steps)});
  EXPECT_EQ(lf::run(c, std::nullopt), steps);
  const auto s = mz::io::read_snapshot(c.out_dir / "snapshot_0000.hdf5");  // at time.end
  // The end time snaps to the grid point steps * dt, within 1e-9 dt of T.
  EXPECT_NEAR(s.info.time, T, 1e-9 * T / steps);
  KeplerResult r;
  const double angle = s.info.time;  // omega = 1: the start rotated by omega t
  for (std::size_t i = 0; i < 2; ++i) {
    const std::size_t j = s.particles.id[i] - 1;  // the run reorders particles (Morton order)
    const double wx = p0.x[j] * std::cos(angle), wy = p0.x[j] * std::sin(angle);
    r.pos_err = std::max(
        r.pos_err, std::hypot(s.particles.x[i] - wx, s.particles.y[i] - wy, s.particles.z[i]));
  }
  const auto rows = timeline_numbers(c.out_dir / "timeline.csv");
  EXPECT_EQ(rows.size(), static_cast<std::size_t>(steps) + 1);  // step 0 and every step
  r.e0 = rows.front()[6];
  for (const auto& row : rows) {
    r.energy_err = std::max(r.energy_err, std::abs(row[6] - r.e0) / std::abs(r.e0));
    r.momentum = std::max(r.momentum, std::hypot(row[7], row[8], row[9]) / row[11]);
  }
  std::printf("dt = T/%d: position error %.3g, max |dE/E| %.3g, max |p|/sum m|v| %.3g\n", steps,
              r.pos_err, r.energy_err, r.momentum);
  return r;
}

}  // namespace

TEST_F(Run, CircularBinaryFollowsKeplerAtSecondOrder) {
  // The KDK leapfrog is second order: after one period the position error (a phase lag; the
  // orbit stays circular) scales as dt^2, so T/100 must be 100 times worse than T/1000 (accepted:
  // 85..115, since higher orders contribute ~(omega dt)^2 = 4e-3 relative at T/100, and a first
  // order scheme would give 10). Absolute: the phase lag is about (omega dt)^2 / 3 per radian
  // (measured 5.8e-5 in position at T/1000); 1e-4 leaves margin but not room for a lower order.
  // Energy: leapfrog errors are bounded oscillations of order (omega dt)^2 / 8 (5e-6 at T/1000).
  // E(0) = -G m1 m2 / (2 d) = -0.105 to rounding. Momentum: pair forces are equal and opposite to
  // rounding, so |p| stays at ~steps ulp of sum m|v| (tolerance 1e-12).
  const fs::path d = temp_dir("kepler");
  const KeplerResult fine = kepler(d, 1000);
  const KeplerResult coarse = kepler(d, 100);
  EXPECT_LT(fine.pos_err, 1e-4);
  EXPECT_GT(fine.pos_err, 0.0);
  const double order_ratio = coarse.pos_err / fine.pos_err;
  EXPECT_GT(order_ratio, 85.0);
  EXPECT_LT(order_ratio, 115.0);
  const double wdt = 2 * std::numbers::pi / 1000;
  EXPECT_LT(fine.energy_err, wdt * wdt / 8);
  EXPECT_LT(coarse.energy_err, 100 * wdt * wdt / 8);
  EXPECT_NEAR(fine.e0, -0.105, 1e-14);
  EXPECT_LT(fine.momentum, 1e-12);
  EXPECT_LT(coarse.momentum, 1e-12);
  fs::remove_all(d);
}

TEST_F(Run, RestartFromCheckpointIsBitIdentical) {
  // Eight bodies, 60 steps with an output between grid points; checkpoints every 20 steps. The run
  // restarted from step 20 must end bit for bit where the unbroken run ends (same thread count).
  const fs::path d = temp_dir("restart");
  mz::Particles p;
  for (int i = 0; i < 8; ++i) {
    const double a = 0.7 * i;
    p.push_back(1, 100 + i, 0.1 + 0.01 * i, {std::cos(a), std::sin(a), 0.1 * i - 0.35},
                {-0.3 * std::sin(a), 0.3 * std::cos(a), 0.01 * i});
  }
  mz::io::write_snapshot(d / "ic.hdf5", p, mz::io::WriteInfo{});
  const std::vector<std::string> common = {"time.end=0.6",
                                           "time.dt=0.01",
                                           "gravity.softening=0.05",
                                           "output.times=[0.255, 0.6]",
                                           "checkpoint.every_steps=20",
                                           "checkpoint.keep=10"};
  auto with = [&](std::string out) {
    auto o = common;
    o.push_back("output.dir=" + out);
    return config(d, o);
  };
  const auto a = with("a");
  EXPECT_EQ(lf::run(a, std::nullopt), 61);  // 60 grid steps, one split by the output at 0.255
  const fs::path ck = a.out_dir / "checkpoints" / mz::io::checkpoint_name(20);
  ASSERT_TRUE(fs::exists(ck));
  const auto b = with("b");
  const long long steps_b = lf::run(b, ck);
  EXPECT_EQ(steps_b, 41);
  for (const char* snap : {"snapshot_0000.hdf5", "snapshot_0001.hdf5"}) {
    const auto sa = mz::io::read_snapshot(a.out_dir / snap);
    const auto sb = mz::io::read_snapshot(b.out_dir / snap);
    EXPECT_TRUE(same_bits(sa.info.time, sb.info.time));
    EXPECT_EQ(sa.particles.id, sb.particles.id);
    EXPECT_TRUE(same_bits(sa.particles.x, sb.particles.x));
    EXPECT_TRUE(same_bits(sa.particles.y, sb.particles.y));
    EXPECT_TRUE(same_bits(sa.particles.z, sb.particles.z));
    EXPECT_TRUE(same_bits(sa.particles.vx, sb.particles.vx));
    EXPECT_TRUE(same_bits(sa.particles.vy, sb.particles.vy));
    EXPECT_TRUE(same_bits(sa.particles.vz, sb.particles.vz));
  }
  // The timeline rows after the restart agree (all but the wall-clock column).
  const auto ta = timeline_numbers(a.out_dir / "timeline.csv");
  const auto tb = timeline_numbers(b.out_dir / "timeline.csv");
  ASSERT_EQ(ta.size(), 62u);
  ASSERT_EQ(tb.size(), 41u);
  for (std::size_t k = 0; k < tb.size(); ++k)
    for (std::size_t col : {0, 1, 2, 3, 4, 6, 7, 8, 9, 11})
      EXPECT_TRUE(same_bits(tb[k][col], ta[21 + k][col])) << "row " << k << " column " << col;
  // Both end with the same final checkpoint state.
  mz::io::RunState ra, rb;
  const auto pa = mz::io::read_checkpoint(mz::io::resolve_checkpoint(a.out_dir), ra);
  const auto pb = mz::io::read_checkpoint(mz::io::resolve_checkpoint(b.out_dir), rb);
  EXPECT_EQ(ra.step, 61u);
  EXPECT_EQ(rb.step, 61u);
  EXPECT_TRUE(same_bits(ra.time, rb.time));
  EXPECT_EQ(ra.next_output, 2u);
  EXPECT_EQ(rb.next_output, 2u);
  EXPECT_TRUE(same_bits(pa.ax, pb.ax));
  EXPECT_TRUE(same_bits(pa.pot, pb.pot));
  fs::remove_all(d);
}
