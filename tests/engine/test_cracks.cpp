// Crack records of bonds that fail: what the record holds, how checkpoints keep it, the
// ParaView crack discs and the history probes that count cracks.
#include <doctest/doctest.h>

#include "checkpoint_edit.hpp"
#include "support.hpp"
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/model.hpp"
#include "io/checkpoint.hpp"
#include "io/snapshot.hpp"
#include "measure/history.hpp"

using namespace talus;
using namespace talus::test;
namespace fs = std::filesystem;

namespace {

constexpr double kR = 1e-3, kV = 0.01, kDt = 1e-6;

// Two touching balls bonded with linearpbond. Ball 1 is held still; ball 2 moves away
// along x at a fixed speed (its x velocity fixed, everything else free), so the bond's
// tensile stress grows by pb_kn * kV * kDt = 1e4 Pa a step and reaches pb_ten = 1e6 Pa
// after about 100 steps. Shear strength is far out of reach.
void build_pair(Model& m, bool with_histories = false) {
  fixed_dt(m, kDt);
  m.energy_tracking = true;
  m.assignment.set_default(ContactType::BallBall, "linearpbond",
                           {{"kn", 1e6}, {"ks", 1e6}, {"pb_kn", 1e12}, {"pb_ks", 1e12},
                            {"pb_ten", 1e6}, {"pb_coh", 1e9}});
  const BallId a = m.add_ball(ball_at(Vec3(0, 0, 0), kR));
  const BallId b = m.add_ball(ball_at(Vec3(2 * kR, 0, 0), kR, 2000, Vec3(kV, 0, 0)));
  m.balls.fix[m.balls.slot(a)] = kFixAll;
  m.balls.fix[m.balls.slot(b)] = kFixVx;
  REQUIRE(m.bond(BondSelection{}) == 1);
  if (with_histories) {
    m.histories.add(m, "n", "cracks", 1);
    m.histories.add(m, "nt", "cracks_tension", 1);
    m.histories.add(m, "ns", "cracks_shear", 1);
    m.histories.add(m, "e", "bond_break", 1);
  }
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Vec3& a, const Vec3& b) {
  return same_bits(a[0], b[0]) && same_bits(a[1], b[1]) && same_bits(a[2], b[2]);
}

void require_same(const Crack& a, const Crack& b) {
  CHECK(same_bits(a.time, b.time));
  CHECK(a.step == b.step);
  CHECK(same_bits(a.pos, b.pos));
  CHECK(same_bits(a.normal, b.normal));
  CHECK(same_bits(a.size, b.size));
  CHECK(a.mode == b.mode);
  CHECK(a.type == b.type);
  CHECK(a.ball1 == b.ball1);
  CHECK(a.piece2 == b.piece2);
  CHECK(a.element == b.element);
  CHECK(a.model == b.model);
  CHECK(same_bits(a.energy, b.energy));
}

// The state that matters here, compared bit for bit.
void require_same(const Model& a, const Model& b) {
  CHECK(a.step() == b.step());
  CHECK(same_bits(a.time(), b.time()));
  REQUIRE(a.balls.size() == b.balls.size());
  for (std::size_t s = 0; s < a.balls.size(); ++s) {
    CHECK(a.balls.id[s] == b.balls.id[s]);
    CHECK(same_bits(a.balls.pos[s], b.balls.pos[s]));
    CHECK(same_bits(a.balls.vel[s], b.balls.vel[s]));
    CHECK(same_bits(a.balls.spin[s], b.balls.spin[s]));
    CHECK(same_bits(a.balls.force[s], b.balls.force[s]));
    CHECK(same_bits(a.balls.moment[s], b.balls.moment[s]));
  }
  CHECK(a.contact_count() == b.contact_count());
  for (std::size_t g = 0; g < a.model_count(); ++g) {
    const ContactGroupBase &A = a.group(std::uint8_t(g)), &B = b.group(std::uint8_t(g));
    REQUIRE(A.size() == B.size());
    for (std::uint32_t i = 0; i < A.size(); ++i)
      for (std::size_t k = 0; k < A.fields().size(); ++k)  // (derived fields too)
        CHECK(same_bits(A.get_derived(i, k, a.balls), B.get_derived(i, k, b.balls)));
  }
  const Energy &x = a.energy(), &y = b.energy();
  CHECK(same_bits(x.body_work, y.body_work));
  CHECK(same_bits(x.boundary_work, y.boundary_work));
  CHECK(same_bits(x.local_damping, y.local_damping));
  CHECK(same_bits(x.slip, y.slip));
  CHECK(same_bits(x.dashpot, y.dashpot));
  CHECK(same_bits(x.bond_break, y.bond_break));
  REQUIRE(a.cracks.size() == b.cracks.size());
  for (std::size_t i = 0; i < a.cracks.size(); ++i) require_same(a.cracks[i], b.cracks[i]);
  REQUIRE(a.histories.size() == b.histories.size());
  for (std::size_t k = 0; k < a.histories.size(); ++k) {
    const History &p = a.histories.all()[k], &q = b.histories.all()[k];
    CHECK(p.steps == q.steps);
    REQUIRE(p.values.size() == q.values.size());
    for (std::size_t i = 0; i < p.values.size(); ++i) CHECK(same_bits(p.values[i], q.values[i]));
  }
}

template <class T>
std::vector<T> read_data(hid_t f, const char* path, hid_t type, std::size_t per_row,
                         std::size_t* rows = nullptr) {
  hid_t d = H5Dopen2(f, path, H5P_DEFAULT);
  REQUIRE(d >= 0);
  hid_t sp = H5Dget_space(d);
  hsize_t dims[2] = {0, 0};
  const int rank = H5Sget_simple_extent_dims(sp, dims, nullptr);
  REQUIRE(rank == (per_row > 1 ? 2 : 1));
  if (per_row > 1) REQUIRE(dims[1] == per_row);
  std::vector<T> v(std::size_t(dims[0]) * per_row);
  if (!v.empty()) REQUIRE(H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0);
  H5Sclose(sp);
  H5Dclose(d);
  if (rows) *rows = std::size_t(dims[0]);
  return v;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t occurrences(const std::string& s, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t p = s.find(part); p != std::string::npos; p = s.find(part, p + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("a bond holds its pair beyond the creation gap, and unbonding ends the contact at once") {
  Model m;
  build_pair(m);
  // 20 steps: ball 2 is 2e-7 m beyond touching (the default rule's creation gap is 0)
  // and the bond, at a fifth of its strength, keeps the contact
  m.cycle(20);
  REQUIRE(m.contact_count() == 1);
  CHECK(m.group(model_index("linearpbond")).common[0].gap == doctest::Approx(20 * kV * kDt).epsilon(1e-6).scale(0));
  // the narrow phase knew the contact as a bond; after unbonding it must not keep it
  BondSelection all;
  all.gap_hi = kInf;
  REQUIRE(m.unbond(all) == 1);
  m.cycle(1);
  CHECK(m.contact_count() == 0);
}

TEST_CASE("a bond pulled apart leaves one tension crack record") {
  Model m(3);
  build_pair(m);
  CHECK(m.cracks.empty());
  std::vector<ContactEvent> broken;
  std::uint64_t event_step = 0;
  m.on_contact_events = [&](Model& x, const std::vector<ContactEvent>& ev) {
    for (const auto& e : ev)
      if (e.kind == ContactEvent::BondBroken) broken.push_back(e), event_step = x.step();
  };
  std::uint64_t broke_at = 0;
  double broke_time = 0;
  for (int i = 0; i < 200; ++i) {
    m.cycle(1);
    if (!m.cracks.empty() && broke_at == 0) broke_at = m.step(), broke_time = m.time();
  }
  REQUIRE(m.cracks.size() == 1);
  const Crack& c = m.cracks[0];
  // Tension grows by 1e4 Pa a step: it reaches 1e6 Pa at step 100 (101 with rounding).
  CHECK(broke_at >= 100);
  CHECK(broke_at <= 101);
  CHECK(c.step == broke_at);
  CHECK(same_bits(c.time, broke_time));
  CHECK(c.mode == Crack::Tension);
  CHECK(c.type == ContactType::BallBall);
  CHECK(std::set<std::uint64_t>{c.ball1, c.piece2} == std::set<std::uint64_t>{1, 2});
  CHECK(c.element == -1);
  CHECK(c.model == model_index("linearpbond"));
  CHECK(c.size == kR);  // pb_rmul * min(R1, R2)
  CHECK(std::abs(std::abs(c.normal[0]) - 1) < 1e-12);
  CHECK(std::abs(c.normal[1]) < 1e-12);
  CHECK(std::abs(c.normal[2]) < 1e-12);
  // Between the balls: the separation is about a micrometre when it breaks.
  CHECK(std::abs(c.pos[0] - kR) < 2e-6);
  CHECK(std::abs(c.pos[1]) < 1e-12);
  CHECK(std::abs(c.pos[2]) < 1e-12);
  // Released strain energy: sigma^2 A / (2 pb_kn), sigma just at or over pb_ten.
  const double A = kPi * kR * kR, e_ten = 1e6 * 1e6 * A / (2 * 1e12);
  CHECK(c.energy >= e_ten * (1 - 1e-9));
  CHECK(c.energy <= e_ten * 1.03);
  CHECK(same_bits(m.energy().bond_break, c.energy));
  // One bond-break event at that step, pointing at the record.
  REQUIRE(broken.size() == 1);
  CHECK(broken[0].crack == 0);
  CHECK(event_step == broke_at);
  // The broken contact is gone once the balls are apart (it is no longer persistent).
  CHECK(m.contact_count() == 0);
}

TEST_CASE("crack records and bond-break energy survive a checkpoint") {
  TempDir dir("cracks_ckpt");
  SUBCASE("saved before the break: the restored run breaks the same bond identically") {
    const std::string path = dir.file("before.h5");
    Model a(5);
    build_pair(a, true);
    a.cycle(50);
    REQUIRE(a.cracks.empty());
    save_checkpoint(a, path);
    Model b;
    restore_checkpoint(b, path);
    require_same(a, b);
    a.cycle(100);
    b.cycle(100);
    REQUIRE(a.cracks.size() == 1);
    require_same(a, b);
  }
  SUBCASE("saved after the break: records and energy come back bit for bit") {
    const std::string path = dir.file("after.h5");
    Model a(5);
    build_pair(a, true);
    a.cycle(150);
    REQUIRE(a.cracks.size() == 1);
    REQUIRE(a.energy().bond_break > 0);
    // A second record of the other mode, on a facet, for every field to differ.
    Crack extra;
    extra.time = 0.125;
    extra.step = 77;
    extra.pos = Vec3(1, -2, 3.5);
    extra.normal = Vec3(0, 0.6, -0.8);
    extra.size = 2.5e-4;
    extra.mode = Crack::Shear;
    extra.type = ContactType::BallFacet;
    extra.ball1 = 2;
    extra.piece2 = (std::uint64_t(9) << 32) | 4;
    extra.element = 3;
    extra.model = model_index("linear");
    extra.energy = 1.0 / 3;
    a.cracks.push_back(extra);
    save_checkpoint(a, path);
    const Energy saved_energy = a.energy();
    {
      Model b;
      restore_checkpoint(b, path);
      require_same(a, b);
      a.cycle(30);
      b.cycle(30);
      require_same(a, b);
    }
    // The file lists this build's model names; records point into that list.
    {
      hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
      REQUIRE(f >= 0);
      const auto model = read_data<std::uint8_t>(f, "/cracks/model", H5T_NATIVE_UINT8, 1);
      REQUIRE(model.size() == 2);
      CHECK(model[0] == model_index("linearpbond"));
      H5Fclose(f);
    }
    // A file from a build whose registry lists the models in another order: the names
    // decide.
    {
      const std::string moved = dir.file("moved.h5");
      fs::copy_file(path, moved);
      edit_file(moved, [](hid_t f) {
        replace_strings(f, "/cracks/models", {"linear", "linearpbond"});
        replace_column<std::uint8_t>(f, "/cracks/model", {1, 0});
      });
      Model b;
      restore_checkpoint(b, moved);
      REQUIRE(b.cracks.size() == 2);
      CHECK(b.cracks[0].model == model_index("linearpbond"));
      CHECK(b.cracks[1].model == model_index("linear"));
    }
    // An older file, written before crack records and bond-break energy existed.
    {
      const std::string old = dir.file("old.h5");
      fs::copy_file(path, old);
      edit_file(old, [](hid_t f) {
        REQUIRE(H5Ldelete(f, "/cracks", H5P_DEFAULT) >= 0);
        REQUIRE(H5Adelete_by_name(f, "/model", "energy_bond_break", H5P_DEFAULT) >= 0);
      });
      Model b;
      restore_checkpoint(b, old);
      CHECK(b.cracks.empty());
      CHECK(b.energy().bond_break == 0);
      CHECK(b.step() == 150);
      CHECK(same_bits(b.energy().dashpot, saved_energy.dashpot));
    }
    // Damaged records: nothing is applied and the error names the item.
    {
      const std::string bad = dir.file("bad_mode.h5");
      fs::copy_file(path, bad);
      edit_file(bad, [](hid_t f) { replace_column<std::uint8_t>(f, "/cracks/mode", {1, 7}); });
      Model b;
      const std::string e = error_of([&] { restore_checkpoint(b, bad); });
      CHECK(contains(e, bad));
      CHECK(contains(e, "/cracks"));
      CHECK(contains(e, "invalid mode 7"));
      CHECK(b.balls.size() == 0);
      CHECK(b.cracks.empty());
      CHECK(b.histories.empty());
    }
    {
      const std::string bad = dir.file("bad_name.h5");
      fs::copy_file(path, bad);
      edit_file(bad, [](hid_t f) { replace_strings(f, "/cracks/models", {"flatjoint9", "linear"}); });
      edit_file(bad, [](hid_t f) { replace_column<std::uint8_t>(f, "/cracks/model", {0, 1}); });
      Model b;
      const std::string e = error_of([&] { restore_checkpoint(b, bad); });
      CHECK(contains(e, "flatjoint9"));
      CHECK(contains(e, "/cracks"));
      CHECK(b.balls.size() == 0);
    }
    {
      const std::string bad = dir.file("bad_index.h5");
      fs::copy_file(path, bad);
      edit_file(bad, [](hid_t f) { replace_column<std::uint8_t>(f, "/cracks/model", {0, 200}); });
      Model b;
      const std::string e = error_of([&] { restore_checkpoint(b, bad); });
      CHECK(contains(e, "invalid model index 200"));
      CHECK(b.balls.size() == 0);
    }
    {
      const std::string bad = dir.file("short.h5");
      fs::copy_file(path, bad);
      edit_file(bad, [](hid_t f) { replace_column<std::uint8_t>(f, "/cracks/type", {0}); });
      Model b;
      const std::string e = error_of([&] { restore_checkpoint(b, bad); });
      CHECK(contains(e, "/cracks/type"));
      CHECK(b.balls.size() == 0);
    }
    // A model that holds crack records is not fresh.
    {
      Model b;
      b.cracks.push_back(extra);
      const std::string e = error_of([&] { restore_checkpoint(b, path); });
      CHECK(contains(e, "freshly constructed"));
      CHECK(b.cracks.size() == 1);
    }
  }
  SUBCASE("a record the engine could not have written is not saved") {
    Model a;
    Crack c;
    c.mode = 0;
    a.cracks.push_back(c);
    const std::string path = dir.file("invalid.h5");
    const std::string e = error_of([&] { save_checkpoint(a, path); });
    CHECK(contains(e, path));
    CHECK(contains(e, "invalid mode 0"));
    CHECK(!fs::exists(path));
  }
}

TEST_CASE("snapshots draw every crack as a disc of 12 triangles") {
  TempDir dir("cracks_snap");
  Model m(2);
  build_pair(m);
  SnapshotWriter out(dir.path.string(), "run");
  m.cycle(50);
  out.write(m);  // no crack yet
  m.cycle(100);
  REQUIRE(m.cracks.size() == 1);
  out.write(m);
  // A shear crack in a general orientation (normal not normalised), as a second disc.
  Crack s = m.cracks[0];
  s.mode = Crack::Shear;
  s.time = 7.5e-5;
  s.pos = Vec3(0.3, -0.2, 0.1);
  s.normal = Vec3(1, -2, 2);  // length 3
  s.size = 4e-4;
  m.cracks.push_back(s);
  out.write(m);

  const std::string x = read_text(out.xdmf_path());
  // The first snapshot has no crack grid, the others one each.
  CHECK(occurrences(x, "<Grid Name=\"cracks\"") == 2);
  const std::size_t first = x.find("<Grid Name=\"snapshot 0\""),
                    second = x.find("<Grid Name=\"snapshot 1\"");
  REQUIRE(first != std::string::npos);
  REQUIRE(second != std::string::npos);
  CHECK(x.substr(first, second - first).find("cracks") == std::string::npos);
  CHECK(contains(x, "<Topology TopologyType=\"Triangle\" NumberOfElements=\"12\">"));
  CHECK(contains(x, "<Topology TopologyType=\"Triangle\" NumberOfElements=\"24\">"));
  CHECK(contains(x, "run_00001.h5:/cracks/vertices"));
  CHECK(contains(x, "<Attribute Name=\"mode\" AttributeType=\"Scalar\" Center=\"Cell\">"));
  CHECK(contains(x, "<Attribute Name=\"time\" AttributeType=\"Scalar\" Center=\"Cell\">"));
  CHECK(contains(x, "<Attribute Name=\"index\" AttributeType=\"Scalar\" Center=\"Cell\">"));

  {
    hid_t f = H5Fopen(out.h5_path(0).c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    REQUIRE(f >= 0);
    std::size_t rows = 1;
    read_data<double>(f, "/cracks/vertices", H5T_NATIVE_DOUBLE, 3, &rows);
    CHECK(rows == 0);
    H5Fclose(f);
  }
  for (std::size_t snap : {std::size_t(1), std::size_t(2)}) {
    CAPTURE(snap);
    const std::size_t nk = snap;  // cracks in this snapshot
    hid_t f = H5Fopen(out.h5_path(snap).c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    REQUIRE(f >= 0);
    std::size_t nv = 0, nt = 0;
    const auto v = read_data<double>(f, "/cracks/vertices", H5T_NATIVE_DOUBLE, 3, &nv);
    const auto t = read_data<std::int64_t>(f, "/cracks/connectivity", H5T_NATIVE_INT64, 3, &nt);
    const auto mode = read_data<std::int32_t>(f, "/cracks/mode", H5T_NATIVE_INT32, 1);
    const auto time = read_data<double>(f, "/cracks/time", H5T_NATIVE_DOUBLE, 1);
    const auto index = read_data<std::uint64_t>(f, "/cracks/index", H5T_NATIVE_UINT64, 1);
    H5Fclose(f);
    REQUIRE(nt == 12 * nk);
    REQUIRE(nv == 13 * nk);
    REQUIRE(mode.size() == nt);
    REQUIRE(time.size() == nt);
    REQUIRE(index.size() == nt);
    auto vertex = [&](std::int64_t i) {
      REQUIRE(i >= 0);
      REQUIRE(std::size_t(i) < nv);
      return Vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
    };
    std::vector<double> area(nk, 0.0);
    std::vector<std::set<std::int64_t>> used(nk);
    for (std::size_t k = 0; k < nt; ++k) {
      const std::size_t ci = index[k];
      REQUIRE(ci < nk);
      const Crack& c = m.cracks[ci];
      CHECK(mode[k] == c.mode);
      CHECK(same_bits(time[k], c.time));
      const Vec3 n = c.normal.normalized();
      Vec3 p[3];
      for (int j = 0; j < 3; ++j) {
        p[j] = vertex(t[3 * k + j]);
        used[ci].insert(t[3 * k + j]);
        const Vec3 d = p[j] - c.pos;
        // In the crack plane, at the centre (first vertex) or on the rim.
        CHECK(std::abs(d.dot(n)) <= 1e-12 * c.size);
        if (j == 0) CHECK(d.norm() == 0);
        else CHECK(std::abs(d.norm() - c.size) <= 1e-12 * c.size);
      }
      const Vec3 cross = (p[1] - p[0]).cross(p[2] - p[0]);
      CHECK(cross.dot(n) > 0);  // all wound the same way, facing along the normal
      area[ci] += 0.5 * cross.norm();
    }
    for (std::size_t ci = 0; ci < nk; ++ci) {
      // A regular 12-gon of circumradius r has area 3 r^2; the fan uses all 13 vertices.
      const double r = m.cracks[ci].size;
      CHECK(std::abs(area[ci] - 3 * r * r) <= 1e-12 * r * r);
      CHECK(used[ci].size() == 13);
    }
    CHECK(mode[0] == Crack::Tension);
    if (nk == 2) CHECK(mode[12] == Crack::Shear);
  }
}

TEST_CASE("history probes count cracks and the released energy") {
  Model m(4);
  build_pair(m, true);
  m.cycle(150);
  REQUIRE(m.cracks.size() == 1);
  const std::uint64_t at = m.cracks[0].step;
  const double e = m.cracks[0].energy;
  const History &n = m.histories.get("n"), &nt = m.histories.get("nt"),
                &ns = m.histories.get("ns"), &eb = m.histories.get("e");
  REQUIRE(n.steps.size() == 150);
  for (std::size_t i = 0; i < n.steps.size(); ++i) {
    const bool after = n.steps[i] >= at;
    CAPTURE(n.steps[i]);
    CHECK(n.values[i] == (after ? 1 : 0));
    CHECK(nt.values[i] == (after ? 1 : 0));
    CHECK(ns.values[i] == 0);
    CHECK(eb.values[i] == (after ? e : 0));
  }
  // A shear record counts in `cracks` and `cracks_shear`.
  Crack s = m.cracks[0];
  s.mode = Crack::Shear;
  m.cracks.push_back(s);
  m.cycle(1);
  CHECK(n.values.back() == 2);
  CHECK(nt.values.back() == 1);
  CHECK(ns.values.back() == 1);

  check_probe("cracks_tension");
  check_probe("bond_break");
  std::string err = error_of([] { check_probe("crack"); });
  CHECK(contains(err, "did you mean 'cracks'"));
  err = error_of([] { check_probe("bond_brake"); });
  CHECK(contains(err, "did you mean 'bond_break'"));
  err = error_of([] { check_probe("cracks 1"); });
  CHECK(contains(err, "takes no further words"));
}
