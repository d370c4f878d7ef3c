// Histories: built-in probes against closed-form motion, sampling at multiples of
// `every`, CSV output, checkpoints (bit-identical data, identical continued sampling)
// and the errors of bad specs.
#include <doctest/doctest.h>

#include "support.hpp"
#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/model.hpp"
#include "core/wall_generators.hpp"
#include "io/checkpoint.hpp"
#include "measure/history.hpp"

using namespace talus;
using namespace talus::test;
namespace fs = std::filesystem;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

// Rows of a CSV file without quoted cells (the header row first).
std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  const std::string text = read_text(path);
  REQUIRE(!text.empty());
  CHECK(text.back() == '\n');
  std::vector<std::vector<std::string>> rows;
  for (const auto& line : split(text.substr(0, text.size() - 1), '\n')) rows.push_back(split(line, ','));
  return rows;
}

double number(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  REQUIRE(end == s.c_str() + s.size());
  return v;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Same name, probe, every, steps, and bit-identical times and values.
void require_same(const std::vector<History>& a, const std::vector<History>& b) {
  REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    CAPTURE(a[k].name);
    CHECK(a[k].name == b[k].name);
    CHECK(a[k].probe == b[k].probe);
    CHECK(a[k].every == b[k].every);
    CHECK(a[k].steps == b[k].steps);
    REQUIRE(a[k].times.size() == b[k].times.size());
    REQUIRE(a[k].values.size() == b[k].values.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < a[k].times.size(); ++i)
      differ += !same_bits(a[k].times[i], b[k].times[i]) + !same_bits(a[k].values[i], b[k].values[i]);
    CHECK(differ == 0);
  }
}

// 48 balls in three layers in a box with a descending lid, random velocities so that
// balls collide with each other and with the walls within a few hundred steps.
void build(Model& m) {
  m.gravity = Vec3(0, 0, -9.81);
  m.energy_tracking = true;
  m.skin = 4e-4;
  const std::vector<NamedValue> p = {{"kn", 1e5}, {"ks", 1e5}, {"fric", 0.5}, {"dp_nratio", 0.1}};
  m.assignment.set_default(ContactType::BallBall, "linear", p);
  m.assignment.set_default(ContactType::BallFacet, "linear", p);
  for (auto& w : make_box("box", Vec3(0, 0, 0), Vec3(11e-3, 11e-3, 12e-3))) m.add_wall(std::move(w));
  m.wall("box.zmax").velocity = Vec3(0, 0, -0.5);
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> u(0, 1);
  for (int iz = 0; iz < 3; ++iz)
    for (int iy = 0; iy < 4; ++iy)
      for (int ix = 0; ix < 4; ++ix) {
        BallSpec b;
        b.radius = 1.0e-3 + 0.2e-3 * u(gen);
        b.pos = Vec3(1.3e-3 + 2.5e-3 * ix, 1.3e-3 + 2.5e-3 * iy, 1.3e-3 + 2.5e-3 * iz);
        b.vel = Vec3(u(gen) - 0.5, u(gen) - 0.5, u(gen) - 0.5) * 2.0;
        b.density = 2650;
        m.add_ball(b);
      }
}

// A custom sampler: the mean ball height.
double mean_z(const Model& m) {
  double s = 0;
  for (std::size_t i = 0; i < m.balls.size(); ++i) s += m.balls.pos[i].z();
  return s / double(m.balls.size());
}

void add_histories(Model& m) {
  m.histories.add(m, "z3", "ball 3 pos z", 5);
  m.histories.add(m, "v7", "ball 7 vel mag", 3);
  m.histories.add(m, "contacts", "contacts", 3);
  m.histories.add(m, "floor", "wall box.zmin force z", 4);
  m.histories.add(m, "lid", "wall 'box.zmax' pos z", 10);
  m.histories.add(m, "ke", "kinetic_energy", 1);
  m.histories.add(m, "se", "strain_energy", 2);
  m.histories.add(m, "ratio", "mean_ratio", 7);
  m.histories.add(m, "slip", "slip", 2);
  m.histories.add(m, "dash", "dashpot", 6);
  m.histories.add(m, "bw", "boundary_work", 5);
  m.histories.add_custom("meanz", mean_z, 2);
}

}  // namespace

TEST_CASE("history: a falling ball's height and speed at the multiples of every") {
  Model m;
  const double g = 9.81, dt = 1e-4, z0 = 1.0;
  m.gravity = Vec3(0, 0, -g);
  fixed_dt(m, dt);
  const BallId id = m.add_ball(ball_at(Vec3(0.1, 0.2, z0), 0.01));
  // A wall far away, moving at a constant velocity.
  const WallId plate = m.add_wall(make_plane("plate", Vec3(5, 0, 0), Vec3(1, 0, 0), 0.1));
  m.wall(plate).velocity = Vec3(0.3, 0, -0.4);

  m.histories.add(m, "z", "ball " + std::to_string(id) + " pos z", 7);
  m.histories.add(m, "vz", "ball 1 vel z", 7);
  m.histories.add(m, "x", "ball 1 pos x", 25);
  m.histories.add(m, "t", "time", 1);
  m.histories.add(m, "n", "step", 10);
  m.histories.add(m, "ke", "kinetic_energy", 50);
  m.histories.add(m, "balls", "balls", 100);
  m.histories.add(m, "plate_x", "wall plate pos x", 20);
  m.histories.add(m, "plate_d", "wall 'plate' disp mag", 20);
  m.histories.add(m, "plate_vz", "wall 1 vel z", 20);
  m.cycle(500);

  const History& z = m.histories.get("z");
  REQUIRE(z.steps.size() == 500 / 7);
  REQUIRE(z.times.size() == z.steps.size());
  REQUIRE(z.values.size() == z.steps.size());
  const History& vz = m.histories.get("vz");
  REQUIRE(vz.steps == z.steps);
  for (std::size_t i = 0; i < z.steps.size(); ++i) {
    const std::uint64_t n = 7 * (i + 1);
    CHECK(z.steps[i] == n);
    const double t = z.times[i];
    CHECK(t == doctest::Approx(double(n) * dt).epsilon(1e-12).scale(0));
    // Central differences with the velocity half a step ahead: v_n = -g n dt and
    // z_n = z0 - g dt^2 n(n+1)/2 = z0 - g t^2/2 - g dt t/2. So the height is within
    // g dt t / 2 of the exact free fall (and lags it by that much).
    const double exact = z0 - 0.5 * g * t * t;
    CHECK(std::abs(z.values[i] - exact) <= 0.5 * g * dt * t * (1 + 1e-6) + 1e-12);
    CHECK(exact - z.values[i] >= 0.5 * g * dt * t * (1 - 1e-6) - 1e-12);
    CHECK(z.values[i] == doctest::Approx(z0 - g * dt * dt * double(n * (n + 1)) / 2).epsilon(1e-12).scale(0));
    CHECK(vz.values[i] == doctest::Approx(-g * t).epsilon(1e-9).scale(0));
  }
  // The last sample is the ball's state after step 497.
  CHECK(z.steps.back() == 497);

  const History& x = m.histories.get("x");
  REQUIRE(x.steps.size() == 20);
  for (double v : x.values) CHECK(v == 0.1);

  const History& t = m.histories.get("t");
  REQUIRE(t.steps.size() == 500);
  for (std::size_t i = 0; i < t.steps.size(); ++i) {
    CHECK(t.steps[i] == i + 1);
    CHECK(same_bits(t.values[i], t.times[i]));
  }
  CHECK(t.times.back() == m.time());

  const History& n = m.histories.get("n");
  REQUIRE(n.steps.size() == 50);
  for (std::size_t i = 0; i < n.steps.size(); ++i) CHECK(n.values[i] == double(n.steps[i]));

  const double mass = m.balls.mass(0);
  const History& ke = m.histories.get("ke");
  REQUIRE(ke.steps.size() == 10);
  for (std::size_t i = 0; i < ke.steps.size(); ++i) {
    const double v = g * double(ke.steps[i]) * dt;
    CHECK(ke.values[i] == doctest::Approx(0.5 * mass * v * v).epsilon(1e-9).scale(0));
  }
  CHECK(m.histories.get("balls").values == std::vector<double>(5, 1.0));

  const History& px = m.histories.get("plate_x");
  const History& pd = m.histories.get("plate_d");
  const History& pv = m.histories.get("plate_vz");
  REQUIRE(px.steps.size() == 25);
  REQUIRE(pd.steps == px.steps);
  REQUIRE(pv.steps == px.steps);
  for (std::size_t i = 0; i < px.steps.size(); ++i) {
    CHECK(px.steps[i] == 20 * (i + 1));
    const double tt = px.times[i];
    CHECK(px.values[i] == doctest::Approx(5 + 0.3 * tt).epsilon(1e-12).scale(0));
    CHECK(pd.values[i] == doctest::Approx(0.5 * tt).epsilon(1e-9).scale(0));
    CHECK(pv.values[i] == -0.4);
  }
}

TEST_CASE("history: CSV output round-trips, with blank cells for unequal every") {
  TempDir dir("csv");
  Model m;
  m.gravity = Vec3(0, 0, -9.81);
  fixed_dt(m, 1e-3);
  m.add_ball(ball_at(Vec3(0, 0, 2), 0.05));
  m.histories.add(m, "a", "ball 1 pos z", 2);
  m.histories.add(m, "b", "ball 1 vel z", 3);
  m.histories.add_custom("c", [](const Model& x) { return 0.1 * double(x.step()) + 1.0 / 3; }, 4);
  m.cycle(12);

  const std::string path = dir.file("h.csv");
  m.histories.write_csv(path);
  const auto rows = read_csv(path);
  REQUIRE(rows.size() == 9);
  CHECK(rows[0] == std::vector<std::string>{"step", "time", "a", "b", "c"});
  const std::vector<std::uint64_t> steps = {2, 3, 4, 6, 8, 9, 10, 12};
  const char* names[] = {"a", "b", "c"};
  for (std::size_t r = 0; r < steps.size(); ++r) {
    const auto& row = rows[r + 1];
    REQUIRE(row.size() == 5);
    CHECK(row[0] == std::to_string(steps[r]));
    const double t = number(row[1]);
    CHECK(t == doctest::Approx(double(steps[r]) * 1e-3).epsilon(1e-12).scale(0));
    for (int k = 0; k < 3; ++k) {
      const History& h = m.histories.get(names[k]);
      const bool due = steps[r] % h.every == 0;
      CAPTURE(names[k]);
      CAPTURE(steps[r]);
      if (!due) {
        CHECK(row[std::size_t(2 + k)].empty());
        continue;
      }
      // 17 significant digits read back to the very same double.
      const std::size_t i = steps[r] / h.every - 1;
      REQUIRE(i < h.values.size());
      CHECK(h.steps[i] == steps[r]);
      CHECK(same_bits(number(row[std::size_t(2 + k)]), h.values[i]));
      CHECK(same_bits(t, h.times[i]));
    }
  }
  CHECK(number(rows[3][4]) == 0.1 * 4 + 1.0 / 3);  // custom c at step 4
  CHECK(number(rows[2][3]) == doctest::Approx(-9.81 * 3e-3).epsilon(1e-12).scale(0));  // b at step 3

  // A selection, in the order given: only the steps those histories were sampled at.
  const std::string path2 = dir.file("ba.csv");
  m.histories.write_csv(path2, {"b", "c"});
  const auto rows2 = read_csv(path2);
  CHECK(rows2[0] == std::vector<std::string>{"step", "time", "b", "c"});
  REQUIRE(rows2.size() == 7);  // 3, 4, 6, 8, 9, 12
  CHECK(rows2[1] == std::vector<std::string>{"3", rows[2][1], rows[2][3], ""});
  CHECK(rows2[2] == std::vector<std::string>{"4", rows[3][1], "", rows[3][4]});
  CHECK(rows2[6][0] == "12");
  CHECK(!rows2[6][2].empty());
  CHECK(!rows2[6][3].empty());

  // Rewriting replaces the file; no temporary file is left.
  m.cycle(3);
  m.histories.write_csv(path2, {"b"});
  const auto rows3 = read_csv(path2);
  REQUIRE(rows3.size() == 6);  // 3, 6, 9, 12, 15
  CHECK(rows3.back()[0] == "15");
  for (const auto& e : fs::directory_iterator(dir.path))
    CHECK(!contains(e.path().filename().string(), ".tmp"));

  // Names that need quoting are quoted.
  m.histories.add(m, "z, in m", "ball 1 pos z", 1);
  const std::string path3 = dir.file("q.csv");
  m.histories.write_csv(path3, {"z, in m"});
  CHECK(read_text(path3) == "step,time,\"z, in m\"\n");  // nothing sampled yet
  m.cycle(1);
  m.histories.write_csv(path3, {"z, in m"});
  CHECK(read_text(path3).rfind("step,time,\"z, in m\"\n16,", 0) == 0);

  const std::string e = error_of([&] { m.histories.write_csv(dir.file("x.csv"), {"bb"}); });
  CHECK(contains(e, "unknown history 'bb'"));
  CHECK(contains(e, "did you mean 'b'"));
  CHECK(!fs::exists(dir.file("x.csv")));
}

TEST_CASE("history: checkpoints keep the data bit-identical and sampling continues identically") {
  TempDir dir("ckpt");
  const std::string path = dir.file("run.h5");
  Model a(3);
  build(a);
  add_histories(a);
  a.cycle(600);
  save_checkpoint(a, path);
  const std::vector<History> at_save = a.histories.all();
  a.cycle(600);
  const std::vector<History> at_end = a.histories.all();
  // The run exercised what the histories measure.
  double max_contacts = 0, max_floor = 0;
  for (double v : a.histories.get("contacts").values) max_contacts = std::max(max_contacts, v);
  for (double v : a.histories.get("floor").values) max_floor = std::max(max_floor, std::abs(v));
  CHECK(max_contacts >= 3);
  CHECK(max_floor > 0);
  CHECK(a.histories.get("slip").values.back() > 0);
  // Collisions dissipate energy after the save too.
  CHECK(a.histories.get("dash").values.back() > at_save[9].values.back());
  CHECK(at_save[9].name == "dash");
  CHECK(a.histories.get("ke").steps.size() == 1200);
  CHECK(a.histories.get("lid").values.back() < a.histories.get("lid").values.front());

  SUBCASE("custom sampler re-attached: everything as the uninterrupted run") {
    Model b;
    restore_checkpoint(b, path);
    require_same(at_save, b.histories.all());
    CHECK(b.histories.get("z3").sampler);
    CHECK(!b.histories.get("meanz").sampler);
    b.histories.add_custom("meanz", mean_z, 2);
    b.cycle(600);
    require_same(at_end, b.histories.all());
  }
  SUBCASE("custom sampler not re-attached: it is skipped, the others continue") {
    Model b;
    restore_checkpoint(b, path);
    b.cycle(600);
    const auto& hs = b.histories.all();
    REQUIRE(hs.size() == at_end.size());
    for (std::size_t k = 0; k < hs.size(); ++k) {
      if (hs[k].name == "meanz") {
        require_same({at_save[k]}, {hs[k]});
      } else {
        require_same({at_end[k]}, {hs[k]});
      }
    }
  }
  SUBCASE("a file without /histories restores with none") {
    const std::string old = dir.file("old.h5");
    fs::copy_file(path, old);
    hid_t f = H5Fopen(old.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(f >= 0);
    REQUIRE(H5Ldelete(f, "/histories", H5P_DEFAULT) >= 0);
    H5Fclose(f);
    Model b;
    restore_checkpoint(b, old);
    CHECK(b.histories.empty());
    CHECK(b.balls.size() == a.balls.size());
    b.cycle(10);
  }
  SUBCASE("restore needs a model without histories") {
    Model b;
    b.histories.add(b, "t", "time", 1);
    const std::string e = error_of([&] { restore_checkpoint(b, path); });
    CHECK(contains(e, "freshly constructed"));
    CHECK(contains(e, "1 histories"));
  }
}

TEST_CASE("history: a probe of a ball deleted before the save restores, then fails to sample") {
  TempDir dir("ckpt_deleted");
  const std::string path = dir.file("run.h5");
  Model a;
  fixed_dt(a, 1e-4);
  a.add_ball(ball_at(Vec3(0, 0, 0), 0.01));
  a.add_ball(ball_at(Vec3(1, 0, 0), 0.01, 2000, Vec3(1, 0, 0)));
  a.histories.add(a, "t", "time", 1);
  a.histories.add(a, "x2", "ball 2 pos x", 2);
  a.cycle(4);
  a.delete_ball(2);
  save_checkpoint(a, path);
  Model b;
  restore_checkpoint(b, path);
  const History& x2 = b.histories.get("x2");
  REQUIRE(x2.values.size() == 2);
  CHECK(x2.values[1] == doctest::Approx(1 + 4e-4).epsilon(1e-12).scale(0));
  b.cycle(1);  // step 5: x2 not due
  const std::string e = error_of([&] { b.cycle(1); });
  CHECK(contains(e, "history 'x2'"));
  CHECK(contains(e, "ball 2"));
  // No history got a sample at the failed step.
  CHECK(b.histories.get("t").steps.back() == 5);
  b.histories.remove("x2");
  b.cycle(1);
  CHECK(b.histories.get("t").steps.back() == 7);
}

TEST_CASE("history: errors for bad specs, names and every") {
  Model m;
  fixed_dt(m, 1e-4);
  m.add_ball(ball_at(Vec3(0, 0, 0), 0.01));
  m.add_wall(make_plane("floor.main", Vec3(0, 0, -1), Vec3(0, 0, 1), 1));
  m.histories.add(m, "t", "time", 1);

  std::string e = error_of([&] { m.histories.add(m, "h", "ball 99 pos z", 1); });
  CHECK(contains(e, "history 'h'"));
  CHECK(contains(e, "'ball 99 pos z'"));
  CHECK(contains(e, "ball 99: no such ball"));

  e = error_of([&] { m.histories.add(m, "f", "wall 1 forse z", 1); });
  CHECK(contains(e, "history 'f'"));
  CHECK(contains(e, "'wall 1 forse z'"));
  CHECK(contains(e, "did you mean 'force'"));

  e = error_of([&] { m.histories.add(m, "k", "kinetic_enrgy", 1); });
  CHECK(contains(e, "did you mean 'kinetic_energy'"));
  e = error_of([&] { m.histories.add(m, "b", "bal 1 pos z", 1); });
  CHECK(contains(e, "'ball'"));
  e = error_of([&] { m.histories.add(m, "c", "ball 1 pos w", 1); });
  CHECK(contains(e, "unknown component 'w'"));
  e = error_of([&] { m.histories.add(m, "c", "ball 1 spn x", 1); });
  CHECK(contains(e, "did you mean 'spin'"));
  e = error_of([&] { m.histories.add(m, "c", "ball 1 pos", 1); });
  CHECK(contains(e, "expected 'ball <id> <quantity> <component>'"));
  e = error_of([&] { m.histories.add(m, "c", "ball one pos x", 1); });
  CHECK(contains(e, "invalid ball id 'one'"));
  e = error_of([&] { m.histories.add(m, "c", "time now", 1); });
  CHECK(contains(e, "takes no further words"));
  e = error_of([&] { m.histories.add(m, "c", "wall floor.mian pos z", 1); });
  CHECK(contains(e, "unknown wall 'floor.mian'"));
  CHECK(contains(e, "did you mean 'floor.main'"));
  e = error_of([&] { m.histories.add(m, "c", "wall 7 pos z", 1); });
  CHECK(contains(e, "wall 7: no such wall"));
  e = error_of([&] { m.histories.add(m, "c", "wall 'floor.main pos z", 1); });
  CHECK(contains(e, "unterminated quote"));
  e = error_of([&] { m.histories.add(m, "c", "", 1); });
  CHECK(contains(e, "empty probe"));

  e = error_of([&] { m.histories.add(m, "t", "step", 1); });
  CHECK(contains(e, "history 't'"));
  CHECK(contains(e, "exists"));
  e = error_of([&] { m.histories.add_custom("t", [](const Model&) { return 1.0; }, 1); });
  CHECK(contains(e, "exists"));
  e = error_of([&] { m.histories.add(m, "s", "step", 0); });
  CHECK(contains(e, "history 's'"));
  CHECK(contains(e, "every 0"));
  e = error_of([&] { m.histories.add_custom("s", [](const Model&) { return 1.0; }, 0); });
  CHECK(contains(e, "every 0"));
  e = error_of([&] { m.histories.add(m, "", "step", 1); });
  CHECK(contains(e, "name must not be empty"));
  e = error_of([&] { m.histories.get("tt"); });
  CHECK(contains(e, "unknown history 'tt'"));
  CHECK(contains(e, "did you mean 't'"));
  e = error_of([&] { m.histories.remove("tt"); });
  CHECK(contains(e, "did you mean 't'"));
  CHECK(m.histories.size() == 1);  // nothing was added by the failed calls

  // Good specs with the same words parse (a quoted name, the magnitude).
  m.histories.add(m, "fz", "wall 'floor.main' force mag", 1);
  m.histories.add(m, "fz2", "wall floor.main moment x", 1);
  m.cycle(2);
  CHECK(m.histories.get("fz").values == std::vector<double>{0, 0});
  CHECK(m.histories.get("fz2").values == std::vector<double>{0, 0});

  // A wall deleted while a history follows it.
  m.delete_wall(1);
  e = error_of([&] { m.cycle(1); });
  CHECK(contains(e, "history 'fz'"));
  CHECK(contains(e, "wall 'floor.main' no longer exists"));
  CHECK(m.histories.get("t").steps.size() == 2);
  m.histories.remove("fz");
  m.histories.remove("fz2");
  m.cycle(1);
  CHECK(m.histories.get("t").steps == std::vector<std::uint64_t>{1, 2, 4});  // 3 failed
}

TEST_CASE("a hook that throws before the forces leaves the forces marked stale") {
  Model m;
  fixed_dt(m, 1e-4);
  m.gravity = Vec3(0, 0, -9.81);
  m.add_ball(ball_at(Vec3(0, 0, 0), 0.01));
  m.cycle(1);
  CHECK(m.forces_valid());
  const int h = m.add_hook(Model::HookPoint::BeforeForces,
                           [](Model&) { throw Error("hook failed"); });
  CHECK(error_of([&] { m.cycle(1); }) == "hook failed");
  CHECK(!m.forces_valid());
  m.remove_hook(h);
  m.cycle(1);
  CHECK(m.forces_valid());
  CHECK(m.step() == 3);
}
