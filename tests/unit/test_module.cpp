// The module seam (issue 15): the particle field table and its generic operations, the
// counter-based random generator, modules' typed state and its checkpoint round trip, the
// registry, the World's particle events, and SPH on an active set with a predicted state.
#include <gtest/gtest.h>
#include <omp.h>

#include <filesystem>
#include <limits>
#include <random>
#include <set>

#include "multizoom/core/counter_random.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/core/fields.hpp"
#include "multizoom/io/checkpoint.hpp"
#include "multizoom/module/module.hpp"
#include "multizoom/none/module.hpp"
#include "multizoom/run/registry.hpp"
#include "multizoom/run/run_config.hpp"
#include "multizoom/sph/hydro.hpp"
#include "sph_test_common.hpp"

namespace mz = multizoom;

namespace {

// A set whose every field holds values distinct per particle and per field.
mz::Particles distinct(std::size_t n) {
  mz::Particles p;
  p.resize(n);
  int f = 0;
  mz::for_each_field(p, [&](auto& v, const mz::Field&) {
    ++f;
    for (std::size_t i = 0; i < n; ++i)
      v[i] = static_cast<std::decay_t<decltype(v[0])>>((f * 37 + 3 * i + 1) % 251);
  });
  return p;
}

// Every field of particle i of a equals that of particle j of b.
bool same_row(const mz::Particles& a, std::size_t i, const mz::Particles& b, std::size_t j) {
  bool ok = true;
  mz::for_each_field_pair(
      const_cast<mz::Particles&>(a), b,
      [&](auto& x, const auto& y, const mz::Field&) { ok = ok && x[i] == y[j]; });
  return ok;
}

}  // namespace

// A member of Particles without its line in kFields would be skipped by every generic operation:
// the table must list every array (all are std::vector, of one size).
TEST(Fields, TableListsEveryArrayOfParticles) {
  EXPECT_EQ(sizeof(mz::Particles), std::size(mz::kFields) * sizeof(std::vector<double>));
  std::set<std::string> names, columns;
  for (const mz::Field& f : mz::kFields) {
    EXPECT_TRUE(names.insert(f.name).second) << "duplicate field " << f.name;
    if (f.dataset[0]) {
      EXPECT_TRUE(columns.insert(std::string(f.dataset) + "/" + std::to_string(f.component)).second)
          << f.dataset;
    }
    EXPECT_LT(f.component, f.components) << f.name;
  }
  mz::Particles p;
  p.resize(7);
  mz::for_each_field(p,
                     [](const auto& v, const mz::Field& f) { EXPECT_EQ(v.size(), 7u) << f.name; });
  // 20 doubles (metallicity and temperature: issue 16), 2 uint64 and 2 bytes.
  EXPECT_EQ(mz::particle_bytes(), 20 * 8 + 2 * 8 + 2 * 1u);
}

TEST(Fields, CopySelectAppendKeepCarryEveryField) {
  const mz::Particles p = distinct(10);
  mz::Particles q = distinct(3);
  mz::copy_row(q, 1, p, 7);
  EXPECT_TRUE(same_row(q, 1, p, 7));
  const std::vector<std::size_t> idx{9, 2, 4};
  const mz::Particles s = mz::select(p, idx);
  ASSERT_EQ(s.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_TRUE(same_row(s, k, p, idx[k]));
  mz::Particles a = p;
  mz::append(a, s);
  ASSERT_EQ(a.size(), 13u);
  EXPECT_TRUE(same_row(a, 12, p, 4));
  mz::Particles k = p;
  EXPECT_EQ(mz::keep_if(k, [](std::size_t i) { return i % 3 == 0; }), 6u);
  ASSERT_EQ(k.size(), 4u);
  for (std::size_t j = 0; j < 4; ++j) EXPECT_TRUE(same_row(k, j, p, 3 * j));
  std::vector<std::size_t> perm{3, 1, 0, 2};
  mz::Particles r = mz::select(p, std::vector<std::size_t>{0, 1, 2, 3});
  r.permute(perm);
  for (std::size_t j = 0; j < 4; ++j) EXPECT_TRUE(same_row(r, j, p, perm[j]));
}

// Star formation changes a particle's type through the World: gas-only fields are zeroed, and the
// change is counted.
TEST(World, EventsAddRemoveAndChangeType) {
  mz::Particles p = distinct(5), ghosts;
  for (auto& t : p.type) t = 0;
  mz::IdAllocator ids;
  ids.reserve_above(p);
  mz::module::Frame frame;
  mz::module::World w(p, ghosts, ids, frame);
  w.change_type(2, 4);
  EXPECT_EQ(p.type[2], 4);
  EXPECT_EQ(p.u[2], 0.0);
  EXPECT_EQ(p.rho[2], 0.0);
  EXPECT_EQ(p.phase[2], 0);
  EXPECT_NE(p.mass[2], 0.0);  // all types carry it
  mz::Particles add = distinct(2);
  add.id = {ids.counter()++, ids.counter()++};
  EXPECT_EQ(w.add(add), 2u);
  EXPECT_EQ(p.size(), 7u);
  EXPECT_EQ(w.remove_if([&](std::size_t i) { return p.type[i] == 4; }), 1u);
  EXPECT_EQ(p.size(), 6u);
  EXPECT_EQ(w.changes(), 3u);
  std::set<std::uint64_t> unique(p.id.begin(), p.id.end());
  EXPECT_EQ(unique.size(), p.size());
}

// The same key gives the same numbers whatever the order and thread of the draws; keys differing
// in ID, step or purpose give different streams; the uniforms have mean 1/2 (5 sigma over 1e5).
TEST(CounterRandom, KeyedStreamsAreOrderFreeAndDistinct) {
  using mz::CounterRandom;
  using mz::RandomPurpose;
  constexpr int n = 20000;
  std::vector<double> serial(n), parallel(n);
  for (int i = 0; i < n; ++i)
    serial[i] =
        CounterRandom::keyed(42, static_cast<std::uint64_t>(i), 7, RandomPurpose::Test).uniform();
#pragma omp parallel for schedule(dynamic, 13) num_threads(2)
  for (int i = n - 1; i >= 0; --i)
    parallel[i] =
        CounterRandom::keyed(42, static_cast<std::uint64_t>(i), 7, RandomPurpose::Test).uniform();
  EXPECT_EQ(serial, parallel);
  const double a = CounterRandom::keyed(42, 5, 7, RandomPurpose::Test).uniform();
  EXPECT_NE(a, CounterRandom::keyed(42, 6, 7, RandomPurpose::Test).uniform());
  EXPECT_NE(a, CounterRandom::keyed(42, 5, 8, RandomPurpose::Test).uniform());
  EXPECT_NE(a, CounterRandom::keyed(42, 5, 7, RandomPurpose::StarFormation).uniform());
  EXPECT_NE(a, CounterRandom::keyed(43, 5, 7, RandomPurpose::Test).uniform());
  double sum = 0;
  CounterRandom r(1, 2);
  constexpr int m = 100000;
  for (int i = 0; i < m; ++i) sum += r.uniform();
  EXPECT_NEAR(sum / m, 0.5, 5 * std::sqrt(1.0 / 12.0 / m));
}

TEST(ModuleState, TypedEntries) {
  mz::ModuleState s;
  s.module = "m";
  s.set("n", std::uint64_t{5});
  s.set("x", 2.5);
  s.set("x", 3.5);
  s.set("name", std::string("a"));
  EXPECT_EQ(s.entries.size(), 3u);
  EXPECT_EQ(s.get_u64("n", 0), 5u);
  EXPECT_EQ(s.get_double("x", 0), 3.5);
  EXPECT_EQ(s.get_double("absent", -1), -1);
  EXPECT_THROW(s.get_u64("x", 0), mz::InputError);
}

// Integers stay integers (2^64 - 1 would not survive a double), and checkpoints written before
// the seam (zoom counters) come back as the zoom module's state and the run's next ID.
TEST(ModuleState, CheckpointRoundTripAndLegacyCounters) {
  namespace fs = std::filesystem;
  const fs::path d =
      fs::temp_directory_path() / ("multizoom_test_module_" + std::to_string(getpid()));
  fs::create_directories(d);
  mz::Particles p = distinct(4);
  for (auto& t : p.type) t = 1;
  for (auto& m : p.mass) m += 1;
  for (auto& ph : p.phase) ph = 0;
  for (auto& z : p.metallicity) z = 0.02;  // within the table's [0, 1]
  p.id = {1, 2, 3, 4};
  mz::io::RunState s;
  s.next_id = std::numeric_limits<std::uint64_t>::max();
  mz::ModuleState a;
  a.module = "alpha";
  a.set("count", std::numeric_limits<std::uint64_t>::max() - 1);
  a.set("energy", -1.25e-300);
  a.set("label", std::string("x y"));
  s.modules = {a};
  mz::io::write_checkpoint(d / "c.hdf5", p, s);
  mz::io::RunState r;
  mz::io::read_checkpoint(d / "c.hdf5", r);
  EXPECT_EQ(r.next_id, s.next_id);
  ASSERT_EQ(r.modules.size(), 1u);
  EXPECT_EQ(r.modules[0].module, "alpha");
  EXPECT_EQ(r.modules[0].get_u64("count", 0), std::numeric_limits<std::uint64_t>::max() - 1);
  EXPECT_EQ(r.modules[0].get_double("energy", 0), -1.25e-300);
  EXPECT_EQ(std::get<std::string>(*r.modules[0].find("label")), "x y");
  mz::io::RunState old;
  old.counters = {{"zoom_next_id", 1234}, {"zoom_in_n", 5}, {"energy_clamped", 0.5}};
  mz::io::write_checkpoint(d / "old.hdf5", p, old);
  mz::io::RunState o;
  mz::io::read_checkpoint(d / "old.hdf5", o);
  ASSERT_EQ(o.modules.size(), 1u);
  EXPECT_EQ(o.modules[0].module, "zoom");
  EXPECT_EQ(o.modules[0].get_double("in_n", 0), 5);
  EXPECT_EQ(o.next_id, 1234u);
  ASSERT_EQ(o.counters.size(), 1u);
  EXPECT_EQ(o.counters[0].first, "energy_clamped");
  fs::remove_all(d);
}

// Every registered module has its sections in the run schema, and none is on by default.
TEST(Registry, ModulesOffByDefault) {
  const auto names = mz::run::module_names();
  for (const char* m : {"zoom", "uniform_field", "constant_heating"})
    EXPECT_NE(std::find(names.begin(), names.end(), m), names.end()) << m;
  const auto schema = mz::run::run_schema();
  auto has = [&](const std::string& s) {
    for (const auto& sec : schema.sections)
      if (sec.name == s) return true;
    return false;
  };
  for (const char* s : {"record", "replay", "uniform_field", "constant_heating"})
    EXPECT_TRUE(has(s));
  YAML::Node root;
  root["ics"]["file"] = "ics.hdf5";
  root["time"]["end"] = 1.0;
  root["time"]["dt"] = 0.1;
  root["gravity"]["softening"] = 0.01;
  const auto c = mz::run::parse_run_config(root, "run.yaml", "/tmp", {});
  mz::module::Frame f;
  EXPECT_TRUE(mz::run::make_modules(c.used, f, mz::Particles{}).empty());
}

// The template module builds when enabled and its verbs change nothing.
TEST(Registry, NoneTemplateDoesNothing) {
  YAML::Node used;
  used["none"]["enabled"] = true;
  mz::module::Frame f;
  mz::Particles p = distinct(3), ghosts;
  const mz::Particles before = p;
  auto m = mz::none::make(used, f, p);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->name(), "none");
  mz::IdAllocator ids;
  mz::module::World w(p, ghosts, ids, f);
  m->start(w, 0.0);
  m->sources(w, {1, 0.0, 0.1, 1.0, 1.0});
  m->after_step(w, {1, 0.0, 0.1, 1.0, 1.0});
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_TRUE(same_row(p, i, before, i));
  used["none"]["enabled"] = false;
  EXPECT_FALSE(mz::none::make(used, f, p));
}

// SPH on an active set gives, on its members, what SPH on a set of only those particles gives
// (the same tree, bit for bit); non-members keep zero hydro accelerations. The predicted state
// is read through the view, not from the particles.
TEST(ActiveSets, SphOnMembersEqualsSphOnTheSubset) {
  mz::Periodicity per;
  per.box = {1, 1, 1};
  mz::Particles p = sphtest::gas_cloud(600, per, 3);
  std::vector<std::size_t> members;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (i % 3 != 1) members.push_back(i);
  mz::sph::HydroParams prm;
  mz::sph::HydroWorkspace ws;
  std::vector<double> vx = p.vx, vy = p.vy, vz = p.vz, u = p.u;
  for (auto& v : vx) v += 0.01;
  for (auto& e : u) e *= 1.1;
  mz::Particles full = p;
  std::vector<double> hov(p.size(), INFINITY);
  const auto st = mz::sph::hydro_step(full, members, mz::Particles{}, per, prm, ws,
                                      {vx.data(), vy.data(), vz.data(), u.data()}, hov);
  mz::Particles sub = mz::select(p, members);
  for (std::size_t k = 0; k < members.size(); ++k) {
    sub.vx[k] = vx[members[k]];
    sub.u[k] = u[members[k]];
  }
  mz::sph::HydroWorkspace ws2;
  const auto st2 = mz::sph::hydro_step(sub, mz::Particles{}, per, prm, ws2);
  EXPECT_EQ(st.forces.min_H_over_vsig, st2.forces.min_H_over_vsig);
  double min_hov = INFINITY;
  for (std::size_t k = 0; k < members.size(); ++k) {
    const std::size_t i = members[k];
    ASSERT_EQ(full.rho[i], sub.rho[k]);
    ASSERT_EQ(full.hax[i], sub.hax[k]);
    ASSERT_EQ(full.dudt[i], sub.dudt[k]);
    min_hov = std::min(min_hov, hov[i]);
  }
  EXPECT_EQ(min_hov, st.forces.min_H_over_vsig);
  for (std::size_t i = 1; i < p.size(); i += 3) {
    EXPECT_EQ(full.hax[i], 0.0);
    EXPECT_EQ(full.rho[i], p.rho[i]);  // not a member: untouched
    EXPECT_EQ(hov[i], INFINITY);
  }
  EXPECT_EQ(full.vx, p.vx);  // the view was read, the particles not changed
  EXPECT_EQ(full.u, p.u);
}

// The neighbour service returns exactly the brute-force set (minimum images in a periodic box),
// and is built once per set and step.
TEST(Neighbours, MatchesBruteForceAndIsBuiltOncePerStep) {
  mz::Particles p = distinct(0);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  for (std::uint64_t i = 0; i < 2000; ++i)
    p.push_back(i % 3 ? 1 : 0, i + 1, 1.0, {u(rng), u(rng), u(rng)}, {0, 0, 0});
  mz::module::Frame f;
  f.periodic = true;
  f.box = {1, 1, 1};
  mz::Particles ghosts;
  mz::IdAllocator ids;
  mz::module::World w(p, ghosts, ids, f);
  int built = 0;
  auto gas = [&](const mz::Particles& q) {
    ++built;
    std::vector<std::size_t> m;
    for (std::size_t i = 0; i < q.size(); ++i)
      if (q.type[i] == 0) m.push_back(i);
    return m;
  };
  const auto& idx = w.neighbours().get("gas", p, gas);
  w.neighbours().get("gas", p, gas);
  EXPECT_EQ(built, 1);
  std::vector<std::uint32_t> stack;
  for (int q = 0; q < 20; ++q) {
    const double x = u(rng), y = u(rng), z = u(rng), r = 0.08;
    std::set<std::size_t> got, want;
    idx.for_each_within(x, y, z, r, stack, [&](std::size_t i, double) { got.insert(i); });
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.type[i] != 0) continue;
      auto d = [](double a) { return a - std::round(a); };
      const double dx = d(p.x[i] - x), dy = d(p.y[i] - y), dz = d(p.z[i] - z);
      if (dx * dx + dy * dy + dz * dz < r * r) want.insert(i);
    }
    EXPECT_EQ(got, want);
  }
  w.set_clock(1, 0.1);
  w.neighbours().get("gas", p, gas);
  EXPECT_EQ(built, 2);
}

// As many ghosts as non-members (n_members + n_ghosts == n): the tree must still be built over
// the members and the ghosts, not over the set's first rows (a bug of the shortcut that used the
// set's own arrays whenever the counts matched).
TEST(ActiveSets, GhostsAsManyAsNonMembers) {
  mz::Periodicity per;
  per.box = {1, 1, 1};
  mz::Particles p = sphtest::gas_cloud(600, per, 5);
  std::vector<std::size_t> members;
  std::vector<std::size_t> others;
  for (std::size_t i = 0; i < p.size(); ++i) (i % 3 != 1 ? members : others).push_back(i);
  mz::Particles ghosts = sphtest::gas_cloud(others.size(), per, 6);
  for (auto& id : ghosts.id) id += 100000;
  mz::sph::HydroParams prm;
  mz::sph::HydroWorkspace ws, ws2;
  mz::Particles full = p;
  mz::sph::hydro_step(full, members, ghosts, per, prm, ws, {});
  mz::Particles sub = mz::select(p, members);
  mz::sph::hydro_step(sub, ghosts, per, prm, ws2);
  for (std::size_t k = 0; k < members.size(); ++k) {
    ASSERT_EQ(full.rho[members[k]], sub.rho[k]) << k;
    ASSERT_EQ(full.hax[members[k]], sub.hax[k]) << k;
  }
}
