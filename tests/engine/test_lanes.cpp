// The linear law's lane form (four contacts at once) gives each contact the same bits as
// the scalar law: lane by lane on random contacts of every branch, and over a whole run.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "contact/flatjoint.hpp"
#include "contact/linear.hpp"
#include "contact/linearpbond.hpp"
#include "core/wall_generators.hpp"
#include "support.hpp"

using namespace talus;
using namespace talus::test;

namespace {

template <class T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

Vec3 unit(std::mt19937_64& g) {
  std::normal_distribution<double> z;
  const Vec3 v(z(g), z(g), z(g));
  return v.normalized();
}

// The four contacts' kinematics as the lane forms read them.
KinematicsLanes lanes_of(const Kinematics (&k)[kLanes]) {
  KinematicsLanes kl;
  auto lanes = [&](auto f) { return gather(f(0), f(1), f(2), f(3)); };
  kl.n = lanes([&](int l) { return k[l].n; });
  kl.n_old = lanes([&](int l) { return k[l].n_old; });
  kl.vrel = lanes([&](int l) { return k[l].vrel; });
  kl.wrel = lanes([&](int l) { return k[l].wrel; });
  kl.wmean = lanes([&](int l) { return k[l].wmean; });
  kl.point = lanes([&](int l) { return k[l].point; });
  kl.gap = D4{k[0].gap, k[1].gap, k[2].gap, k[3].gap};
  kl.r1 = D4{k[0].r1, k[1].r1, k[2].r1, k[3].r1};
  kl.r2 = D4{k[0].r2, k[1].r2, k[2].r2, k[3].r2};
  kl.dt = k[0].dt;
  return kl;
}

// Lane l of a lane form's result against the scalar law's.
void check_same_result(const ForceResult& out, const LanesResult& r, std::size_t l) {
  CHECK(same_bits(out.force, lane(r.force, l)));
  CHECK(same_bits(out.moment, lane(r.moment, l)));
  CHECK(same_bits(out.k_tran, r.k_tran[l]));
  CHECK(same_bits(out.k_shear, r.k_shear[l]));
  CHECK(same_bits(out.k_rot, r.k_rot[l]));
  CHECK(out.slip_changed == (r.slip_changed[l] != 0));
}

// A joint's whole state against another's, element by element.
void check_same_joint(const FlatJointState& a, const FlatJointState& b) {
  CHECK(same_bits(a.fj_gap, b.fj_gap));
  CHECK(same_bits(a.fj_thetab, b.fj_thetab));
  CHECK(same_bits(a.fj_t1_local, b.fj_t1_local));
  REQUIRE(a.el.size() == b.el.size());
  for (std::size_t e = 0; e < a.el.size(); ++e) {
    CHECK(a.el.state(e) == b.el.state(e));
    CHECK(a.el.slip(e) == b.el.slip(e));
    CHECK(same_bits(a.el.fs(e), b.el.fs(e)));
  }
}

}  // namespace

TEST_CASE("the linear law's lane form: the scalar law's bits in every branch") {
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> z;
  int engaged = 0, slid = 0, stuck = 0, unloaded = 0, incremental = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    LinearState s[kLanes], t[kLanes];
    LinearShared p[kLanes];
    Kinematics k[kLanes];
    for (std::size_t l = 0; l < kLanes; ++l) {
      const double pick = u(g);
      p[l].fric = pick < 0.1 ? 0.0 : u(g);
      p[l].rgap = pick > 0.9 ? 1e-5 * z(g) : 0.0;
      s[l].kn = std::pow(10, 3 + 3 * u(g));
      s[l].ks = u(g) < 0.1 ? 0.0 : s[l].kn * u(g);
      s[l].lin_mode = u(g) < 0.2 ? 1 : 0;
      s[l].slip = u(g) < 0.3 ? 1 : 0;
      s[l].fn = u(g) < 0.2 ? 0.0 : 0.1 * u(g);
      // shear forces near the friction limit (both sides), or none
      s[l].fs = u(g) < 0.2 ? Vec3::Zero() : Vec3(0.05 * z(g) * unit(g));
      k[l].type = ContactType::BallBall;
      k[l].first = false;
      k[l].dt = 1e-6;
      k[l].n = unit(g);
      k[l].n_old = (k[l].n + 1e-3 * unit(g)).normalized();
      s[l].fs -= s[l].fs.dot(k[l].n_old) * k[l].n_old;  // in the old contact plane
      k[l].gap = u(g) < 0.05 ? 0.0 : 1e-5 * z(g);
      k[l].vrel = 0.1 * z(g) * unit(g);
      k[l].wmean = 100 * z(g) * unit(g);
      k[l].wrel = Vec3::Zero();
      k[l].point = Vec3::Zero();
      k[l].r1 = k[l].r2 = 1e-3;
      t[l] = s[l];
    }
    const KinematicsLanes kl = lanes_of(k);
    LinearState* sp[kLanes] = {&t[0], &t[1], &t[2], &t[3]};
    const LinearShared* pp[kLanes] = {&p[0], &p[1], &p[2], &p[3]};
    LanesResult r;
    REQUIRE(LinearModel::force_lanes(sp, pp, kl, r));
    for (std::size_t l = 0; l < kLanes; ++l) {
      CAPTURE(trial);
      CAPTURE(l);
      const bool was_loaded = s[l].fs.squaredNorm() > 0;
      ForceResult out;
      LinearModel::force(s[l], p[l], k[l], out);
      CHECK(same_bits(s[l].fn, t[l].fn));
      CHECK(same_bits(s[l].fs, t[l].fs));
      CHECK(s[l].slip == t[l].slip);
      check_same_result(out, r, l);
      if (k[l].gap - p[l].rgap < 0) {
        ++engaged;
        if (s[l].lin_mode) ++incremental;
        if (p[l].fric * s[l].fn <= 0 && !was_loaded) ++unloaded;
        else if (s[l].slip) ++slid;
        else ++stuck;
      }
    }
  }
  // every branch was taken, many times
  CHECK(engaged > 6000);
  CHECK(slid > 500);
  CHECK(stuck > 500);
  CHECK(unloaded > 100);
  CHECK(incremental > 500);
}

TEST_CASE("the linear law's lane form: a frame turned past 120 degrees goes to the scalar law") {
  LinearState s[kLanes];
  LinearShared p[kLanes];
  KinematicsLanes k;
  k.n = gather(Vec3::UnitX(), Vec3::UnitX(), Vec3::UnitX(), Vec3::UnitX());
  k.n_old = gather(Vec3::UnitX(), Vec3::UnitX(), Vec3(-1, 0.1, 0).normalized(), Vec3::UnitX());
  k.vrel = k.wmean = k.point = gather(Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
  k.gap = splat(-1e-6);
  k.dt = 1e-6;
  for (auto& x : s) x.kn = x.ks = 1e4, x.fn = 0.01, x.fs = Vec3(0, 1e-3, 0);
  LinearState* sp[kLanes] = {&s[0], &s[1], &s[2], &s[3]};
  const LinearShared* pp[kLanes] = {&p[0], &p[1], &p[2], &p[3]};
  LanesResult r;
  CHECK_FALSE(LinearModel::force_lanes(sp, pp, k, r));
  for (const auto& x : s) CHECK(x.fs == Vec3(0, 1e-3, 0));  // nothing changed
}

TEST_CASE("a frictional pile with the lane form: the same bits as the scalar law, any thread count") {
  // Energy tracking runs the scalar law (the lane form keeps no energy), so a run with it
  // and one without compare the two paths over thousands of contact-steps.
  struct State {
    std::vector<Vec3> pos, vel, spin, force;
    std::size_t contacts;
  };
  auto run = [](int threads, bool energy) {
    Model m(5);
    m.set_threads(threads);
    m.energy_tracking = energy;
    m.gravity = Vec3(0, 0, -500);  // (a pile within a few thousand steps)
    fixed_dt(m, 2e-6);
    const double L = 0.01;
    for (auto& w : make_box("box", Vec3(0, 0, 0), Vec3(L, L, 3 * L))) m.add_wall(std::move(w));
    m.assignment.set_default(ContactType::BallBall, "linear", {{"kn", 1e4}, {"ks", 5e3}, {"fric", 0.4}});
    m.assignment.set_default(ContactType::BallFacet, "linear", {{"kn", 2e4}, {"ks", 2e4}, {"fric", 0.2}});
    std::uniform_real_distribution<double> u(0, 1);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j)
        for (int k = 0; k < 12; ++k) {
          BallSpec b = ball_at(Vec3((i + 0.5) * L / 6, (j + 0.5) * L / 6, (k + 0.5) * L / 6),
                               0.35e-3 + 0.4e-3 * u(m.rng));
          b.vel = Vec3(u(m.rng) - 0.5, u(m.rng) - 0.5, u(m.rng) - 0.5) * 0.2;
          b.spin = Vec3(u(m.rng) - 0.5, u(m.rng) - 0.5, u(m.rng) - 0.5) * 100;
          m.add_ball(b);
        }
    m.cycle(10000);
    return State{m.balls.pos, m.balls.vel, m.balls.spin, m.balls.force, m.contact_count()};
  };
  const State a = run(1, false), b = run(2, false), c = run(2, true);
  CHECK(a.contacts > 800);  // a pile: most batches of four are full
  CHECK(a.pos == b.pos);
  CHECK(a.spin == b.spin);
  CHECK(a.pos == c.pos);
  CHECK(a.vel == c.vel);
  CHECK(a.spin == c.spin);
  CHECK(a.force == c.force);
}

TEST_CASE("the flat joint's lane form: the scalar law's bits, or declined with nothing changed") {
  // Half the batches are the common case (one layout, no element failing, the gap field
  // nearly flat), which the lane form must take; the others may be anything, and what it
  // takes of those must match too, partly open unbonded elements (the sector integral)
  // among them.
  std::mt19937_64 g(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> z;
  int taken = 0, declined = 0, unbonded = 0, slid = 0, partly = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const bool common = trial % 2 == 0;
    FlatJointState s[kLanes], t[kLanes];
    FlatJointShared p[kLanes];
    Kinematics k[kLanes];
    const std::int32_t nal = u(g) < 0.2 ? 4 : 3, nr = u(g) < 0.1 ? 2 : 1;
    for (std::size_t l = 0; l < kLanes; ++l) {
      p[l].fj_nal = common || u(g) < 0.8 ? nal : 5;
      p[l].fj_nr = nr;
      p[l].fj_emod = 15e9;
      p[l].fj_kratio = 2.5;
      p[l].fj_ten = common ? 1e9 : 2e6;
      p[l].fj_coh = common ? 1e9 : 2e7 * u(g);
      p[l].fj_fric = u(g);
      p[l].fj_fa = u(g) < 0.3 ? 30 * u(g) : 0;
      p[l].fj_cohres = u(g) < 0.3 ? 1e5 : 0;
      FlatJointModel::bond(s[l], p[l]);
      for (std::size_t e = 0; e < s[l].el.size(); ++e) {
        const std::int32_t state = u(g) < 0.6 ? FlatJointModel::Bonded : std::int32_t(3 * u(g));
        s[l].el.set(e, state, state != FlatJointModel::Bonded && u(g) < 0.5);
        s[l].el.fs(e) = {0.2 * z(g), 0.2 * z(g)};
      }
      const double phi = 2 * kPi * u(g);
      s[l].fj_t1_local = {std::cos(phi), std::sin(phi)};
      s[l].fj_gap = 2e-7 * z(g);
      const double bend = common ? 2e-7 : 2e-4;  // (common: the gap field is nearly flat, no element partly open)
      s[l].fj_thetab = {bend * z(g), bend * z(g)};
      k[l].type = ContactType::BallBall;
      k[l].first = false;
      k[l].dt = 1e-7;
      k[l].r1 = 1e-3 * (0.5 + u(g));
      k[l].r2 = 1e-3 * (0.5 + u(g));
      k[l].n = unit(g);
      k[l].n_old = (k[l].n + 1e-3 * unit(g)).normalized();
      k[l].gap = 1e-7 * z(g);
      k[l].vrel = 1e-2 * z(g) * unit(g);
      k[l].wrel = 10 * z(g) * unit(g);
      k[l].wmean = 10 * z(g) * unit(g);
      k[l].point = 1e-2 * unit(g);
      t[l] = s[l];
    }
    const KinematicsLanes kl = lanes_of(k);
    FlatJointState* sp[kLanes] = {&t[0], &t[1], &t[2], &t[3]};
    const FlatJointShared* pp[kLanes] = {&p[0], &p[1], &p[2], &p[3]};
    LanesResult r;
    const bool ok = FlatJointModel::force_lanes(sp, pp, kl, r);
    CAPTURE(trial);
    if (!ok) {
      ++declined;
      for (std::size_t l = 0; l < kLanes; ++l) check_same_joint(s[l], t[l]);
      continue;
    }
    ++taken;
    for (std::size_t l = 0; l < kLanes; ++l) {
      CAPTURE(l);
      std::vector<BondBreak> breaks;
      ForceResult out;
      out.breaks = &breaks;
      FlatJointModel::force(s[l], p[l], k[l], out);
      // an unbonded element whose outer circle the zero line of the gap field crosses
      const double R = p[l].fj_rmul * std::min(k[l].r1, k[l].r2);
      const double beta = std::hypot(s[l].fj_thetab[0], s[l].fj_thetab[1]);
      for (std::size_t e = 0; e < s[l].el.size(); ++e) {
        if (s[l].el.state(e) == FlatJointModel::Bonded) continue;
        ++unbonded;
        const double r2 = R * double(std::int64_t(e) / p[l].fj_nal + 1) / double(p[l].fj_nr);
        partly += std::abs(s[l].fj_gap) < beta * r2;
      }
      check_same_joint(s[l], t[l]);
      for (std::size_t e = 0; e < s[l].el.size(); ++e) slid += s[l].el.slip(e);
      CHECK(breaks.empty());  // (failures are declined)
      check_same_result(out, r, l);
    }
  }
  CHECK(taken > 1800);  // nearly every common batch
  CHECK(declined > 1000);
  CHECK(slid > 500);
  CHECK(unbonded > 5000);
  CHECK(partly > 500);
}

TEST_CASE("a flat-jointed bar pulled apart with the lane form: the same bits and cracks as the scalar law") {
  struct State {
    std::vector<Vec3> pos, spin;
    std::size_t cracks;
  };
  auto run = [](int threads, bool energy) {
    Model m(9);
    m.set_threads(threads);
    m.energy_tracking = energy;
    fixed_dt(m, 2e-8);
    m.assignment.set_default(ContactType::BallBall, "flatjoint",
                             {{"fj_emod", 1e9}, {"fj_kratio", 2.5}, {"fj_nal", 3}, {"fj_ten", 2e5}, {"fj_coh", 1e6},
                              {"fj_fric", 0.5}});
    const double R = 0.5e-3, a = 1.998 * R;  // (touching with a slight overlap: the contacts exist)
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        for (int k = 0; k < 10; ++k) {
          BallSpec b = ball_at(Vec3(i * a, j * a, k * a), R * (1 + 0.001 * u(m.rng)));
          // the ends pulled apart, a little shear and spin to turn the joints
          b.vel = Vec3(0.02 * u(m.rng), 0.02 * u(m.rng), (k - 4.5) * 0.2);
          b.spin = Vec3(u(m.rng), u(m.rng), u(m.rng)) * 50;
          m.add_ball(b);
        }
    m.update_forces();
    REQUIRE(m.bond(BondSelection{}) > 300);
    m.cycle(3000);
    return State{m.balls.pos, m.balls.spin, m.cracks.size()};
  };
  const State a = run(1, false), b = run(2, false), c = run(1, true);
  CHECK(a.cracks > 50);  // the bar broke
  CHECK(a.cracks == c.cracks);
  CHECK(a.pos == b.pos);
  CHECK(a.pos == c.pos);
  CHECK(a.spin == c.spin);
}

TEST_CASE("the parallel bond's lane form: the scalar law's bits, or declined with nothing changed") {
  std::mt19937_64 g(13);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> z;
  int taken = 0, declined = 0, bonds = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const bool strong = trial % 2 == 0;  // (half the batches with bonds too strong to fail)
    LinearPBondState s[kLanes], t[kLanes];
    LinearPBondShared p[kLanes];
    Kinematics k[kLanes];
    for (std::size_t l = 0; l < kLanes; ++l) {
      p[l].fric = u(g) < 0.5 ? 0.0 : u(g);
      p[l].pb_rmul = 0.5 + u(g);
      p[l].pb_mcf = u(g);
      p[l].pb_ten = strong ? 1e30 : 1e6 * u(g);
      p[l].pb_coh = strong ? 1e30 : 1e6 * u(g);
      p[l].pb_fa = u(g) < 0.3 ? 30 * u(g) : 0;
      s[l].kn = u(g) < 0.5 ? 0.0 : 1e5 * u(g);
      s[l].ks = s[l].kn * u(g);
      s[l].lin_mode = 1;
      s[l].fn = u(g) < 0.3 ? 0.0 : 0.1 * u(g);
      s[l].pb_kn = 1e12 * u(g);
      s[l].pb_ks = 4e11 * u(g);
      s[l].pb_state = u(g) < 0.8 ? LinearPBondModel::Bonded : std::int64_t(3 * u(g));
      s[l].pb_fn = 0.5 * z(g);
      s[l].pb_mt = 1e-4 * z(g);
      k[l].type = ContactType::BallBall;
      k[l].first = false;
      k[l].dt = 1e-7;
      k[l].r1 = 1e-3 * (0.5 + u(g));
      k[l].r2 = 1e-3 * (0.5 + u(g));
      k[l].n = unit(g);
      k[l].n_old = (k[l].n + 1e-3 * unit(g)).normalized();
      const Vec3 a = unit(g), b = unit(g);
      s[l].pb_fs = u(g) < 0.2 ? Vec3::Zero() : Vec3(0.3 * (a - a.dot(k[l].n_old) * k[l].n_old));
      s[l].pb_mb = u(g) < 0.2 ? Vec3::Zero() : Vec3(1e-4 * (b - b.dot(k[l].n_old) * k[l].n_old));
      s[l].fs = Vec3(0.01 * z(g) * (b - b.dot(k[l].n_old) * k[l].n_old));
      k[l].gap = 1e-7 * z(g);
      k[l].vrel = 1e-2 * z(g) * unit(g);
      k[l].wrel = 10 * z(g) * unit(g);
      k[l].wmean = 10 * z(g) * unit(g);
      k[l].point = Vec3::Zero();
      t[l] = s[l];
    }
    const KinematicsLanes kl = lanes_of(k);
    LinearPBondState* sp[kLanes] = {&t[0], &t[1], &t[2], &t[3]};
    const LinearPBondShared* pp[kLanes] = {&p[0], &p[1], &p[2], &p[3]};
    LanesResult r;
    const bool ok = LinearPBondModel::force_lanes(sp, pp, kl, r);
    CAPTURE(trial);
    if (!ok) {
      ++declined;
      for (std::size_t l = 0; l < kLanes; ++l) CHECK(same_bits(s[l], t[l]));
      continue;
    }
    ++taken;
    for (std::size_t l = 0; l < kLanes; ++l) {
      CAPTURE(l);
      bonds += s[l].pb_state == LinearPBondModel::Bonded;
      std::vector<BondBreak> breaks;
      ForceResult out;
      out.breaks = &breaks;
      LinearPBondModel::force(s[l], p[l], k[l], out);
      CHECK(breaks.empty());
      CHECK(same_bits(s[l], t[l]));
      check_same_result(out, r, l);
    }
  }
  CHECK(taken > 1900);  // every strong batch
  CHECK(declined > 1000);
  CHECK(bonds > 6000);
}
