// Checkpoints (restore and continue is bit-identical, errors name the file) and ParaView
// snapshots (HDF5 files plus an XDMF index that parses as XML).
#include <doctest/doctest.h>

#include "checkpoint_edit.hpp"
#include "support.hpp"
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/model.hpp"
#include "core/wall_generators.hpp"
#include "io/checkpoint.hpp"
#include "io/snapshot.hpp"

using namespace talus;
using namespace talus::test;
namespace fs = std::filesystem;

namespace {

// ------------------------------------------------------------------ the model

// ~300 balls of random radius in a box of facet walls: 36 columns of touching balls on
// the floor, each column sliding sideways, so that columns collide with each other and
// with the walls under gravity. A moving, spinning lid; a group with a rule of its own;
// ball and wall attributes; a small skin so that rebuilds and storage reorders happen on
// both sides of the checkpoint.
void build(Model& m, std::size_t n_balls = 300, std::uint64_t seed = 2024) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u(0, 1);
  m.gravity = Vec3(0, 0, -9.81);
  m.timestep.kind = TimestepMode::Auto;
  m.skin = 5e-5;
  m.energy_tracking = true;
  m.reorder_every = 3;
  m.assignment.set_default(ContactType::BallBall, "linear",
                           {{"kn", 1e5}, {"ks", 1e5}, {"fric", 0.5}, {"dp_nratio", 0.1}});
  m.assignment.set_default(ContactType::BallFacet, "linear",
                           {{"kn", 1e5}, {"ks", 1e5}, {"fric", 0.5}, {"dp_nratio", 0.1}});
  const GroupMask special = m.group_names.mask("special");
  m.assignment.add_rule(m.assignment.make_rule(
      "special pairs", int(ContactType::BallBall), special, 0, "linear",
      {{"kn", 2e5}, {"ks", 1e5}, {"fric", 0.3}, {"dp_nratio", 0.2}}));

  const int side = 6, columns = side * side;
  const double s = 2.5e-3, x0 = 1.75e-3;
  std::vector<Vec3> column_vel(columns);
  for (auto& v : column_vel) v = Vec3(u(gen) - 0.5, u(gen) - 0.5, 0) * 0.3;
  std::vector<double> top(columns, 0.0);
  std::vector<BallSpec> specs;
  for (std::size_t i = 0; i < n_balls; ++i) {
    const int c = int(i % columns);
    BallSpec b;
    b.radius = 0.8e-3 + 0.4e-3 * u(gen);
    b.pos = Vec3(x0 + s * (c % side), x0 + s * (c / side), top[c] + b.radius);
    top[c] += 2 * b.radius;
    b.density = 2650;
    b.vel = column_vel[c] + Vec3(u(gen) - 0.5, u(gen) - 0.5, 0) * 0.02;
    b.spin = Vec3(u(gen) - 0.5, u(gen) - 0.5, u(gen) - 0.5) * 10;
    b.damp = i % 3 == 0 ? 0.1 : 0.0;
    if (i % 7 == 0) b.groups = special;
    specs.push_back(b);
  }
  const double height = *std::max_element(top.begin(), top.end()) + 0.1e-3;
  for (auto& w : make_box("box", Vec3(0, 0, 0), Vec3(16e-3, 16e-3, height)))
    m.add_wall(std::move(w));
  Wall& lid = m.wall("box.zmax");
  lid.velocity = Vec3(0, 0, -0.05);
  lid.spin = Vec3(0, 0, 2.0);  // turns in its plane: normals are rotated, not recomputed
  lid.attributes["fric"] = 0.4;
  m.set_wall_group(lid.id, "lid");
  // Tumbling outside the box: its normals drift from the ones its vertices would give.
  Wall paddle = make_plane("paddle", Vec3(30e-3, 8e-3, 8e-3), Vec3(0.3, 0.2, 1), 5e-3);
  paddle.spin = Vec3(3, 1, 0.5);
  paddle.one_sided = true;
  m.add_wall(std::move(paddle));

  for (const auto& b : specs) {
    const BallId id = m.add_ball(b);
    m.balls.attribute("tag")[m.balls.slot(id)] = u(gen);
  }
  m.balls.attribute("wet")[m.balls.slot(5)] = 1.0;
  m.balls.use_applied();
  m.balls.applied_force[m.balls.slot(9)] = Vec3(0, 0, 1e-4);
  m.balls.fix[m.balls.slot(11)] = kFixWz;
}

// Everything compared after the continued runs, as raw doubles and integers.
struct Record {
  std::vector<double> reals;
  std::vector<std::uint64_t> ints;
  std::size_t ball_contacts = 0, facet_contacts = 0;
};

void put(Record& r, const Vec3& v) { r.reals.insert(r.reals.end(), {v[0], v[1], v[2]}); }

Record record(const Model& m) {
  Record r;
  r.reals.push_back(m.time());
  r.reals.push_back(m.dt());
  r.ints.push_back(m.step());
  r.ints.push_back(m.rebuild_count());
  const Balls& B = m.balls;
  for (std::size_t s = 0; s < B.size(); ++s) {
    r.ints.push_back(B.id[s]);
    put(r, B.pos[s]);
    put(r, B.vel[s]);
    put(r, B.spin[s]);
    put(r, B.force[s]);
    put(r, B.moment[s]);
    put(r, B.disp[s]);
  }
  for (const auto& c : m.clumps) {
    put(r, c.pos);
    put(r, c.vel);
    put(r, c.L);
    put(r, c.q.vec());
    r.reals.push_back(c.q.w());
    for (BallId id : c.pebbles) r.ints.push_back(id);
  }
  for (const auto& w : m.walls) {
    for (const auto& v : w.vertices) put(r, v);
    for (const auto& n : w.normal) put(r, n);
    put(r, w.force);
    put(r, w.moment);
  }
  for (std::size_t g = 0; g < m.model_count(); ++g) {
    const ContactGroupBase& G = m.group(std::uint8_t(g));
    for (std::size_t i = 0; i < G.size(); ++i) {
      const ContactCommon& c = G.common[i];
      r.ints.push_back(c.id1);
      r.ints.push_back(c.piece2);
      put(r, c.force);
      put(r, c.moment);
      put(r, c.normal);
      for (std::size_t k = 0; k < G.fields().size(); ++k) put(r, G.get_derived(std::uint32_t(i), k, m.balls));
      (c.type == ContactType::BallBall ? r.ball_contacts : r.facet_contacts)++;
    }
  }
  const Energy& e = m.energy();
  r.reals.insert(r.reals.end(), {e.body_work, e.boundary_work, e.local_damping, e.slip,
                                 e.dashpot, m.kinetic_energy(), m.strain_energy()});
  return r;
}

// Bitwise equality: == on the values, and the same bytes (so -0 and +0 differ).
void require_identical(const Record& a, const Record& b) {
  REQUIRE(a.ints.size() == b.ints.size());
  REQUIRE(a.reals.size() == b.reals.size());
  CHECK(a.ints == b.ints);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.reals.size(); ++i)
    if (!(a.reals[i] == b.reals[i]) || std::memcmp(&a.reals[i], &b.reals[i], sizeof(double)))
      ++differ;
  CHECK(differ == 0);
}

// Runs `before` steps, lets `edit` change the model, saves, runs `after` more; restores
// the checkpoint into a new model, runs `after` steps and requires identical results.
void check_restart(const std::function<void(Model&)>& make, std::uint64_t before,
                   std::uint64_t after, const std::function<void(Model&)>& edit,
                   Record* at_save = nullptr, Record* at_end = nullptr) {
  TempDir dir("ckpt");
  const std::string path = dir.file("run.h5");
  Model a(7);
  make(a);
  a.cycle(before);
  if (edit) edit(a);
  save_checkpoint(a, path);
  const Record saved = record(a);
  std::mt19937_64 rng_saved = a.rng;
  a.cycle(after);
  const Record direct = record(a);

  Model b;
  restore_checkpoint(b, path);
  require_identical(saved, record(b));
  CHECK(b.rng == rng_saved);
  CHECK(b.seed() == a.seed());
  CHECK(b.balls.next_id() == a.balls.next_id());
  CHECK(b.next_wall_id() == a.next_wall_id());
  b.cycle(after);
  require_identical(direct, record(b));
  CHECK(b.time() == a.time());
  CHECK(b.step() == a.step());
  CHECK(b.rebuild_count() == a.rebuild_count());
  CHECK(b.rng == a.rng);
  if (at_save) *at_save = saved;
  if (at_end) *at_end = direct;
  // No temporary file is left next to the checkpoint.
  for (const auto& e : fs::directory_iterator(dir.path))
    CHECK(e.path().filename().string() == "run.h5");
}

// Replaces a string attribute (a file edited by hand, or by a newer program).
void set_string_attr(const std::string& file, const char* obj, const char* name,
                     const char* value) {
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  REQUIRE(f >= 0);
  REQUIRE(H5Adelete_by_name(f, obj, name, H5P_DEFAULT) >= 0);
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate_by_name(f, obj, name, t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  REQUIRE(a >= 0);
  REQUIRE(H5Awrite(a, t, &value) >= 0);
  H5Aclose(a);
  H5Sclose(sp);
  H5Tclose(t);
  H5Fclose(f);
}

}  // namespace

TEST_CASE("restore and continue is bit-identical") {
  Record start, end;
  check_restart([](Model& m) { build(m); }, 300, 300, nullptr, &start, &end);
  // The comparison covers a run with real contacts of both kinds, and rebuilds with
  // storage reorders (every third rebuild) after the restore.
  CHECK(end.ints[1] >= start.ints[1] + 3);
  CHECK(end.ball_contacts > 100);
  CHECK(end.facet_contacts > 20);
}

TEST_CASE("restore is bit-identical with clumps falling among the balls") {
  auto with_clumps = [](Model& m) {
    build(m);
    std::vector<BallId> ids;
    for (std::size_t s = 0; s < m.balls.size(); s += 4) ids.push_back(m.balls.id[s]);
    std::sort(ids.begin(), ids.end());
    m.replace_by_clumps(make_clump_template({Vec3(0, 0, 0), Vec3(0.7, 0, 0), Vec3(0, 0.6, 0)}, {1, 0.8, 0.7}, 32),
                        ids);
  };
  Record start, end;
  check_restart(with_clumps, 300, 300, nullptr, &start, &end);
  CHECK(end.ball_contacts > 100);
}

TEST_CASE("restore is bit-identical with a pressure layer pushing balls towards an axis") {
  // A membrane (motion/pressure_layer.hpp) on a third of the balls, its loaded height
  // bounded by the lid: the layer is data, kept in the checkpoint with its id.
  auto with_layer = [](Model& m) {
    build(m);
    const GroupMask g = m.group_names.mask("membrane");
    for (std::size_t s = 0; s < m.balls.size(); s += 3) m.balls.groups[s] |= g;
    PressureLayer p;
    p.group = g, p.point = Vec3(8e-3, 8e-3, 0), p.axis = Vec3(0, 0, 2), p.stress = 50;
    p.arc = 1e-3, p.height = 1e-3, p.hi_wall = m.wall("box.zmax").id;
    m.add_pressure_layer(p);
    m.remove_pressure_layer(m.add_pressure_layer(p));  // ids are not reused
    p.stress = 20, p.hi_wall = 0;
    m.add_pressure_layer(p);
  };
  check_restart(with_layer, 300, 300, nullptr);
  TempDir dir("ckpt_layer");
  Model a;
  with_layer(a);
  save_checkpoint(a, dir.file("layer.h5"));
  Model b;
  restore_checkpoint(b, dir.file("layer.h5"));
  REQUIRE(b.pressure_layers().size() == 2);
  CHECK(b.next_pressure_layer_id() == 4);
  for (std::size_t k = 0; k < 2; ++k) {
    const PressureLayer &x = a.pressure_layers()[k], &y = b.pressure_layers()[k];
    CHECK(y.id == x.id);
    CHECK(y.group == x.group);
    CHECK(y.point == x.point);
    CHECK(y.axis == x.axis);
    CHECK(y.stress == x.stress);
    CHECK(y.arc == x.arc);
    CHECK(y.height == x.height);
    CHECK(y.lo_wall == x.lo_wall);
    CHECK(y.hi_wall == x.hi_wall);
  }
  CHECK(b.pressure_layers()[1].id == 3);
  CHECK(b.pressure_layers()[0].hi_wall == b.wall("box.zmax").id);
}

TEST_CASE("restore is bit-identical in Measure time-step mode and with a pending rebuild") {
  auto small = [](Model& m) {
    build(m, 80, 99);
    m.timestep.kind = TimestepMode::Measure;
    m.timestep.measure_steps = 50;
  };
  SUBCASE("saved while measuring") { check_restart(small, 20, 120, nullptr); }
  SUBCASE("saved after the time step froze") { check_restart(small, 100, 100, nullptr); }
  SUBCASE("saved right after balls were edited (rebuild pending, forces stale)") {
    check_restart([](Model& m) { build(m, 80, 5); }, 100, 100, [](Model& m) {
      m.add_ball(BallSpec{Vec3(8e-3, 8e-3, 0.6e-3), 0.5e-3, 2650, Vec3(0.1, 0, 0)});
      m.balls.pos[m.balls.slot(3)] += Vec3(1e-5, 0, 0);
      m.delete_ball(40);
    });
  }
  SUBCASE("saved after the rules changed (rebuild pending, forces valid)") {
    check_restart([](Model& m) { build(m, 80, 6); }, 100, 100, [](Model& m) {
      // Appended, so the rule indices of existing contacts stay valid.
      m.assignment.add_rule(m.assignment.make_rule(
          "lid", int(ContactType::BallFacet), 0, m.group_names.mask("lid"), "linear",
          {{"kn", 3e5}, {"ks", 3e5}, {"fric", 0.1}}));
      m.rules_changed();
    });
  }
  SUBCASE("saved before the first step") {
    check_restart([](Model& m) { build(m, 80, 8); }, 0, 100, nullptr);
  }
}

TEST_CASE("an empty model restores, and a second save replaces the file") {
  TempDir dir("ckpt_empty");
  const std::string path = dir.file("empty.h5");
  Model a(11);
  a.gravity = Vec3(1, 2, 3);
  a.timestep.kind = TimestepMode::Fixed;
  a.timestep.fixed = 1e-6;
  save_checkpoint(a, path);
  save_checkpoint(a, path);
  Model b;
  restore_checkpoint(b, path);
  CHECK(b.balls.size() == 0);
  CHECK(b.walls.empty());
  CHECK(b.gravity == a.gravity);
  CHECK(b.timestep.kind == TimestepMode::Fixed);
  CHECK(b.timestep.fixed == 1e-6);
  CHECK(b.seed() == 11);
  CHECK(b.rng == a.rng);
}

TEST_CASE("restore errors name the file and the item") {
  TempDir dir("ckpt_err");
  const std::string missing = dir.file("missing.h5");
  {
    Model m;
    const std::string e = error_of([&] { restore_checkpoint(m, missing); });
    CHECK(contains(e, missing));
  }
  // An HDF5 file that some other program wrote.
  const std::string other = dir.file("other.h5");
  {
    hid_t f = H5Fcreate(other.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    REQUIRE(f >= 0);
    const hsize_t n = 4;
    const double v[4] = {1, 2, 3, 4};
    hid_t sp = H5Screate_simple(1, &n, nullptr);
    hid_t d = H5Dcreate2(f, "data", H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v);
    H5Dclose(d);
    H5Sclose(sp);
    H5Fclose(f);
    Model m;
    const std::string e = error_of([&] { restore_checkpoint(m, other); });
    CHECK(contains(e, other));
    CHECK(contains(e, "not a Talus checkpoint"));
  }
  // Not HDF5 at all.
  const std::string text = dir.file("notes.h5");
  {
    std::ofstream(text) << "not a checkpoint\n";
    Model m;
    const std::string e = error_of([&] { restore_checkpoint(m, text); });
    CHECK(contains(e, text));
    CHECK(contains(e, "not a Talus checkpoint"));
  }
  // A good checkpoint, then damaged copies.
  const std::string good = dir.file("good.h5");
  {
    Model m;
    build(m, 40, 1);
    m.cycle(20);
    save_checkpoint(m, good);
  }
  {
    Model m;
    m.add_ball(BallSpec{Vec3::Zero(), 1e-3});
    const std::string e = error_of([&] { restore_checkpoint(m, good); });
    CHECK(contains(e, good));
    CHECK(contains(e, "freshly constructed"));
  }
  {
    const std::string bad = dir.file("no_vel.h5");
    fs::copy_file(good, bad);
    hid_t f = H5Fopen(bad.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(f >= 0);
    REQUIRE(H5Ldelete(f, "/balls/vel", H5P_DEFAULT) >= 0);
    H5Fclose(f);
    Model m;
    const std::string e = error_of([&] { restore_checkpoint(m, bad); });
    CHECK(contains(e, bad));
    CHECK(contains(e, "/balls/vel"));
    CHECK(m.balls.size() == 0);  // nothing applied before everything was read
  }
  {
    // a damaged element count of a flat joint: refused before any element is made
    const std::string joint = dir.file("joint.h5"), bad = dir.file("bad_count.h5");
    {
      Model m;
      m.assignment.set_default(ContactType::BallBall, "flatjoint", {{"fj_kn", 1e12}, {"fj_ks", 1e12}, {"fj_nal", 3}});
      m.add_ball(BallSpec{Vec3::Zero(), 1e-3});
      m.add_ball(BallSpec{Vec3(2e-3, 0, 0), 1e-3});
      REQUIRE(m.bond(BondSelection{}) == 1);
      save_checkpoint(m, joint);
    }
    fs::copy_file(joint, bad);
    edit_file(bad, [](hid_t f) {
      replace_column<std::uint64_t>(f, "/contacts/flatjoint/element_count", {std::uint64_t(1) << 60});
    });
    Model m;
    const std::string e = error_of([&] { restore_checkpoint(m, bad); });
    CHECK(contains(e, bad));
    CHECK(contains(e, "rows, but '/contacts/flatjoint/element_count' adds up to 1152921504606846976"));
    CHECK(m.balls.size() == 0);
    Model ok;
    restore_checkpoint(ok, joint);
    CHECK(ok.group(model_index("flatjoint")).element_count(0) == 3);
  }
  {
    // balls that could not have been made: refused, and the model keeps no balls
    const std::string twice = dir.file("id_twice.h5"), negative = dir.file("negative_radius.h5");
    const std::string huge = dir.file("id_beyond_32_bits.h5");
    fs::copy_file(good, twice);
    fs::copy_file(good, negative);
    fs::copy_file(good, huge);
    std::vector<std::uint64_t> ids(40);
    for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = i + 1;
    ids[7] = 3;
    edit_file(twice, [&](hid_t f) { replace_column<std::uint64_t>(f, "/balls/id", ids); });
    ids[7] = kMaxBallId + 1;  // (contacts keep ids in 32 bits; the index of slots is by id)
    edit_file(huge, [&](hid_t f) {
      replace_column<std::uint64_t>(f, "/balls/id", ids);
      const std::uint64_t next = kMaxBallId + 2;  // (past the check against the next id)
      hid_t g = H5Gopen2(f, "/balls", H5P_DEFAULT);
      hid_t a = H5Aopen(g, "next_id", H5P_DEFAULT);
      REQUIRE(H5Awrite(a, H5T_NATIVE_UINT64, &next) >= 0);
      H5Aclose(a);
      H5Gclose(g);
    });
    edit_file(negative, [](hid_t f) {
      hid_t d = H5Dopen2(f, "/balls/radius", H5P_DEFAULT);
      std::vector<double> r(40);
      REQUIRE(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, r.data()) >= 0);
      r[5] = -r[5];
      REQUIRE(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, r.data()) >= 0);
      H5Dclose(d);
    });
    for (const auto& [file, what] : {std::pair(twice, "ball 3: id in use"), std::pair(negative, "radius"),
                                     std::pair(huge, "ball id 4294967296 is beyond the largest")}) {
      Model m;
      const std::string e = error_of([&] { restore_checkpoint(m, file); });
      CAPTURE(e);
      CHECK(contains(e, file));
      CHECK(contains(e, what));
      CHECK(m.balls.size() == 0);
      CHECK(m.balls.pos.empty());
      CHECK(m.add_ball(BallSpec{Vec3::Zero(), 1e-3}) == 1);  // a usable, empty set of balls
    }
  }
  {
    // a damaged random-number state: found while reading, before the model is touched
    const std::string bad = dir.file("bad_rng.h5");
    fs::copy_file(good, bad);
    edit_file(bad, [](hid_t f) { replace_strings(f, "/model/rng", {"not a generator"}); });
    Model m;
    const Vec3 gravity0 = m.gravity;
    const std::string e = error_of([&] { restore_checkpoint(m, bad); });
    CHECK(contains(e, bad));
    CHECK(contains(e, "/model/rng"));
    CHECK(m.gravity == gravity0);  // nothing applied
    CHECK(m.balls.size() == 0);
  }
  {
    // a contact field this build does not know (not one it retired): state it could not hold
    const std::string bad = dir.file("bad_field.h5");
    fs::copy_file(good, bad);
    edit_file(bad, [](hid_t f) { replace_strings(f, "/contacts/linear/field_names", {"kn", "knn"}); });
    Model m;
    const std::string e = error_of([&] { restore_checkpoint(m, bad); });
    CHECK(contains(e, bad));
    CHECK(contains(e, "knn"));
    CHECK(contains(e, "/contacts/linear"));
    CHECK(contains(e, "did you mean 'kn'"));
    CHECK(m.balls.size() == 0);
  }
  {
    const std::string bad = dir.file("bad_model.h5");
    fs::copy_file(good, bad);
    set_string_attr(bad, "/assignment/default_0", "model", "flatjoint9");
    Model m;
    const std::string e = error_of([&] { restore_checkpoint(m, bad); });
    CHECK(contains(e, bad));
    CHECK(contains(e, "flatjoint9"));
    CHECK(contains(e, "/assignment/default_0"));
    CHECK(contains(e, "did you mean 'flatjoint'"));
  }
  {
    const std::string bad = dir.file("bad_format.h5");
    fs::copy_file(good, bad);
    set_string_attr(bad, "/", "format", "something else");
    Model m;
    const std::string e = error_of([&] { restore_checkpoint(m, bad); });
    CHECK(contains(e, bad));
    CHECK(contains(e, "not a Talus checkpoint"));
  }
  // Saving into a directory that does not exist names the path and the reason.
  {
    Model m;
    const std::string nowhere = dir.file("no/such/dir/run.h5");
    const std::string e = error_of([&] { save_checkpoint(m, nowhere); });
    CHECK(contains(e, nowhere));
  }
}

// ------------------------------------------------------------------ snapshots

namespace {

// A minimal well-formedness parser: elements, attributes, text, comments, the XML
// declaration and the predefined entities. Throws std::runtime_error on bad input.
struct XmlNode {
  std::string name;
  std::map<std::string, std::string> attrs;
  std::vector<XmlNode> children;
};

class XmlParser {
 public:
  explicit XmlParser(std::string s) : s_(std::move(s)) {}
  XmlNode parse() {
    skip_space();
    if (s_.compare(i_, 5, "<?xml") == 0) {
      const auto e = s_.find("?>", i_);
      if (e == std::string::npos) fail("unterminated declaration");
      i_ = e + 2;
    }
    skip_misc();
    XmlNode root = element();
    skip_misc();
    if (i_ != s_.size()) fail("content after the root element");
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error("XML error at " + std::to_string(i_) + ": " + why);
  }
  void skip_space() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  void skip_misc() {
    for (;;) {
      skip_space();
      if (s_.compare(i_, 4, "<!--") != 0) return;
      const auto e = s_.find("-->", i_);
      if (e == std::string::npos) fail("unterminated comment");
      i_ = e + 3;
    }
  }
  std::string name() {
    const std::size_t b = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) ||
                              s_[i_] == '_' || s_[i_] == ':' || s_[i_] == '-' || s_[i_] == '.'))
      ++i_;
    if (i_ == b) fail("expected a name");
    return s_.substr(b, i_ - b);
  }
  void check_text(const std::string& t) const {
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (t[k] == '<') fail("'<' in text or attribute");
      if (t[k] != '&') continue;
      const auto e = t.find(';', k);
      if (e == std::string::npos) fail("unterminated entity");
      const std::string ent = t.substr(k + 1, e - k - 1);
      if (ent != "amp" && ent != "lt" && ent != "gt" && ent != "quot" && ent != "apos" &&
          (ent.empty() || ent[0] != '#'))
        fail("unknown entity &" + ent + ";");
    }
  }
  XmlNode element() {
    if (i_ >= s_.size() || s_[i_] != '<') fail("expected '<'");
    ++i_;
    XmlNode n;
    n.name = name();
    for (;;) {
      skip_space();
      if (s_.compare(i_, 2, "/>") == 0) {
        i_ += 2;
        return n;
      }
      if (i_ < s_.size() && s_[i_] == '>') {
        ++i_;
        break;
      }
      const std::string a = name();
      skip_space();
      if (i_ >= s_.size() || s_[i_] != '=') fail("expected '='");
      ++i_;
      skip_space();
      if (i_ >= s_.size() || (s_[i_] != '"' && s_[i_] != '\'')) fail("expected a quote");
      const char q = s_[i_++];
      const auto e = s_.find(q, i_);
      if (e == std::string::npos) fail("unterminated attribute value");
      const std::string v = s_.substr(i_, e - i_);
      check_text(v);
      if (!n.attrs.emplace(a, v).second) fail("attribute " + a + " given twice");
      i_ = e + 1;
    }
    for (;;) {
      const auto lt = s_.find('<', i_);
      if (lt == std::string::npos) fail("unterminated element " + n.name);
      check_text(s_.substr(i_, lt - i_));
      i_ = lt;
      if (s_.compare(i_, 4, "<!--") == 0) {
        skip_misc();
        continue;
      }
      if (s_.compare(i_, 2, "</") == 0) {
        i_ += 2;
        if (name() != n.name) fail("mismatched end tag for " + n.name);
        skip_space();
        if (i_ >= s_.size() || s_[i_] != '>') fail("expected '>'");
        ++i_;
        return n;
      }
      n.children.push_back(element());
    }
  }
  std::string s_;
  std::size_t i_ = 0;
};

void find_all(const XmlNode& n, const std::string& name, std::vector<const XmlNode*>& out) {
  if (n.name == name) out.push_back(&n);
  for (const auto& c : n.children) find_all(c, name, out);
}

// Rows of a dataset in an HDF5 file.
hsize_t rows_of(const std::string& file, const char* dataset) {
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  hid_t d = H5Dopen2(f, dataset, H5P_DEFAULT);
  REQUIRE(d >= 0);
  hid_t sp = H5Dget_space(d);
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(sp, dims, nullptr);
  H5Sclose(sp);
  H5Dclose(d);
  H5Fclose(f);
  return dims[0];
}

}  // namespace

TEST_CASE("snapshots: one HDF5 file per write and an XDMF time series") {
  TempDir dir("snap");
  const std::string out = (dir.path / "out" / "deeper").string();  // created by write()
  Model m;
  build(m, 120, 3);
  SnapshotWriter w(out, "run");
  std::vector<double> times;
  std::vector<std::size_t> contacts;
  for (int k = 0; k < 3; ++k) {
    m.cycle(k == 0 ? 0 : 150);
    w.write(m);
    times.push_back(m.time());
    contacts.push_back(m.contact_count());
  }
  CHECK(w.count() == 3);
  for (int k = 0; k < 3; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "run_%05d.h5", k);
    const std::string h5 = (fs::path(out) / name).string();
    REQUIRE(fs::exists(h5));
    CHECK(h5 == w.h5_path(std::size_t(k)));
    CHECK(rows_of(h5, "/balls/position") == m.balls.size());
    CHECK(rows_of(h5, "/balls/radius") == m.balls.size());
    CHECK(rows_of(h5, "/walls/connectivity") == 14);  // 7 walls of 2 triangles
    CHECK(rows_of(h5, "/contacts/connectivity") == contacts[std::size_t(k)]);
    CHECK(rows_of(h5, "/contacts/points") == 2 * contacts[std::size_t(k)]);
  }
  CHECK(contacts.back() > 0);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    ++files;
    CHECK(!contains(e.path().filename().string(), ".tmp"));
  }
  CHECK(files == 4);

  std::ifstream in(w.xdmf_path());
  REQUIRE(in);
  std::stringstream ss;
  ss << in.rdbuf();
  XmlNode root;
  REQUIRE_NOTHROW(root = XmlParser(ss.str()).parse());
  CHECK(root.name == "Xdmf");
  CHECK(root.attrs["Version"] == "3.0");
  std::vector<const XmlNode*> tseries;
  find_all(root, "Grid", tseries);
  REQUIRE(!tseries.empty());
  CHECK(tseries[0]->attrs.at("CollectionType") == "Temporal");
  std::vector<const XmlNode*> tv;
  find_all(root, "Time", tv);
  REQUIRE(tv.size() == 3);
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string v = tv[k]->attrs.at("Value");
    double t = -1;
    std::from_chars(v.data(), v.data() + v.size(), t);
    CHECK(t == times[k]);
  }
  // Each step names the grids and the right file.
  const XmlNode& step2 = tseries[0]->children[2];
  std::map<std::string, std::string> topo;
  for (const auto& g : step2.children)
    if (g.name == "Grid")
      for (const auto& c : g.children)
        if (c.name == "Topology") topo[g.attrs.at("Name")] = c.attrs.at("TopologyType");
  CHECK(topo["balls"] == "Polyvertex");
  CHECK(topo["walls"] == "Triangle");
  CHECK(topo["contacts"] == "Polyline");
  CHECK(contains(ss.str(), "run_00002.h5:/balls/position"));
}
