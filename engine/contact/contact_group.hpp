#pragma once
// The contacts of one model, stored contiguously (common data and the model's State in
// parallel arrays) so that the force law runs as a tight loop: one virtual call per
// model per step, none per contact.
#include <omp.h>

#include <bitset>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "contact/assignment.hpp"
#include "contact/contact.hpp"
#include "contact/field.hpp"
#include "contact/property_table.hpp"
#include "core/balls.hpp"
#include "core/det_sum.hpp"
#include "core/error.hpp"
#include "core/memory_use.hpp"
#include "core/periodic.hpp"
#include "core/wall.hpp"
#include "detect/pairs.hpp"

namespace talus {

struct ForceContext {
  const Balls& balls;
  const std::vector<Wall>& walls;
  BallBallPairs& bb;
  BallFacetPairs& bf;
  double dt;
  bool energy;  // keep the dissipation increments (energy tracking)
  // the ball-ball contacts' timestep stiffnesses are wanted (the automatic step); a
  // facet's always are, for its wall's servo
  bool stiffness;
  PeriodicCell cell;  // ball-ball branch vectors go to the nearest image
};

// Reads or writes a declared member (a number or a vector) of a struct as a Vec3.
template <class T, class V>
void read_member(const T& obj, const V& member, Vec3& out) {
  std::visit(
      [&](auto m) {
        using U = typename member_type<decltype(m)>::type;
        if constexpr (std::is_same_v<U, Vec3>) out = obj.*m;
        else if constexpr (std::is_same_v<U, InPlane>) out = Vec3((obj.*m)[0], (obj.*m)[1], 0);
        else out[0] = double(obj.*m);
      },
      member);
}
template <class T, class V>
void write_member(T& obj, const V& member, const Vec3& v) {
  std::visit(
      [&](auto m) {
        using U = typename member_type<decltype(m)>::type;
        if constexpr (std::is_same_v<U, Vec3>) obj.*m = v;
        else if constexpr (std::is_same_v<U, InPlane>) obj.*m = InPlane{v[0], v[1]};
        else obj.*m = U(v[0]);
      },
      member);
}

// Looks up a named attribute of a piece (ball or wall), for property inheritance.
using PieceLookup = std::function<std::optional<double>(std::string_view)>;

class ContactGroupBase {
 public:
  static constexpr std::size_t kMaxFields = 64;  // fields per model (Model checks)
  virtual ~ContactGroupBase() = default;
  virtual std::string_view name() const = 0;
  virtual const std::vector<FieldInfo>& fields() const = 0;
  std::size_t size() const { return common.size(); }

  // Creates a contact: declared defaults, then the rule's values, then inheritance for
  // the properties the rule left alone, then the model's init. Returns its index.
  virtual std::uint32_t create(const ContactCommon& c, const ContactRule& rule,
                               const InitContext& ic, const PieceLookup& p1,
                               const PieceLookup& p2) = 0;
  // Removes contact i; the last one moves into its place.
  virtual void remove(std::uint32_t i) = 0;
  // Reorders the contacts: each moves to the index its pair's entry gives, in bb for a
  // ball-ball contact and bf for a ball-facet one (a permutation of the contacts). The
  // results of the last compute are not carried (the next compute rewrites them).
  virtual void permute(const std::vector<std::int32_t>& bb, const std::vector<std::int32_t>& bf) = 0;
  virtual bool persistent(std::uint32_t i) const = 0;
  virtual void compute(ForceContext& ctx) = 0;
  // Strain energy stored in the contacts, from their state and the geometry of the last
  // force computation (computed when asked, not by the loop every step).
  virtual double strain_energy(const Balls& balls) const = 0;
  // Field access by declaration index (component 0 for scalars). A derived field
  // (FieldInfo::derived: it follows from the state and the pieces' radii, or is a result
  // of the last compute) is read with get_derived and cannot be set.
  virtual Vec3 get(std::uint32_t i, std::size_t field) const = 0;
  virtual Vec3 get_derived(std::uint32_t i, std::size_t field, const Balls& balls) const = 0;
  virtual void set(std::uint32_t i, std::size_t field, const Vec3& v) = 0;
  // Several fields of contact i at once (a restore): a model with shared property sets
  // then makes one new set, not one per field.
  virtual void set_fields(std::uint32_t i, std::span<const PropValue> values) = 0;
  virtual void resize(std::size_t n) = 0;
  // Bonded models: install a bond at contact i (false if the model has no bond), or
  // remove it.
  virtual bool can_bond() const = 0;
  virtual void bond(std::uint32_t i) = 0;
  virtual void unbond(std::uint32_t i) = 0;
  // Models whose contacts hold a variable number of elements (flat joints): their
  // declarations and per-contact access (checkpoints, Lua). Empty for the others.
  virtual const std::vector<FieldInfo>& element_fields() const = 0;
  virtual std::size_t element_count(std::uint32_t i) const = 0;
  // (stored fields; get_derived_element reads the derived ones too)
  virtual Vec3 get_element(std::uint32_t i, std::size_t e, std::size_t field) const = 0;
  virtual Vec3 get_derived_element(std::uint32_t i, std::size_t e, std::size_t field, const Balls& balls) const = 0;
  virtual void set_element(std::uint32_t i, std::size_t e, std::size_t field, const Vec3& v) = 0;
  virtual void resize_elements(std::uint32_t i, std::size_t n) = 0;
  // Bytes held by the model's per-contact state (elements on the heap included) and by
  // its shared property sets.
  virtual std::size_t state_bytes() const = 0;
  virtual std::size_t set_bytes() const = 0;
  // ... by the common data, and by the results of the last compute.
  std::size_t common_bytes() const { return held_bytes(common); }
  std::size_t result_bytes() const {
    return held_bytes(breaks) + held_bytes(stiffness) + held_bytes(de_slip) + held_bytes(de_dashpot) +
           held_bytes(dashpot);
  }

  // Per contact: pieces, geometry and, after a compute, its force and moment.
  std::vector<ContactCommon> common;
  // Bond failures of the last compute, in contact order.
  std::vector<BondBreak> breaks;
  // Per-contact results of the last compute: timestep stiffnesses, energy dissipated
  // (only while energy is tracked; empty otherwise) and slip changes for events.
  // Indexed by contact, as `common`: each thread writes its own block of contacts.
  std::vector<ContactStiffness> stiffness;
  std::vector<double> de_slip, de_dashpot;
  // The dashpot force on piece 2 (field fd): kept only while a property set of the model
  // has dashpots (empty otherwise, and then read as zero); while kept, one per contact.
  // Unlike the other results it is carried when contacts are made, moved or removed,
  // so it can be read (and saved) at any time.
  std::vector<Vec3> dashpot;
};

// The shared property set of a model: M::Shared, or nothing.
struct Unshared {};
template <class M>
struct SharedOf {
  using type = Unshared;
};
template <class M>
  requires requires { typename M::Shared; }
struct SharedOf<M> {
  using type = typename M::Shared;
};

template <class M>
class ContactGroup final : public ContactGroupBase {
 public:
  using State = typename M::State;
  static constexpr bool kHasElements = requires { M::element_fields(); };
  // Element fields that follow from the joint's stored state (M::derived_element_fields()):
  // listed after the stored ones.
  static constexpr bool kDerivedElements = requires { M::derived_element_fields(); };
  // Contact fields that follow from the stored state and the radii (M::derived_fields()):
  // listed after the stored fields.
  static constexpr bool kDerived = requires { M::derived_fields(); };
  // Models whose properties live in shared sets (property_table.hpp): M::Shared with
  // its declarations M::shared_fields(), and State::shared, the contact's set. Field
  // index k < shared_count() is shared field k, the others M::fields()[k - shared_count()].
  static constexpr bool kShared = requires { typename M::Shared; };
  using Shared = typename SharedOf<M>::type;
  // Only bonded models have contacts that outlive their creation gap. A model with
  // shared sets bonds in the layout its set gives (the flat joint's elements).
  static constexpr bool kBondsWithShared = requires(State& s, const Shared& p) { M::bond(s, p); };
  static constexpr bool kBondable = requires(State& s) { M::bond(s); } || kBondsWithShared;
  // Models with dashpots (M::dashpot(set): whether a set has them): their force is the
  // field fd, listed last.
  static constexpr bool kDashpot = requires(const Shared& p) { M::dashpot(p); };
  // Models whose sets can be inconsistent (M::check(set) throws: the flat joint's modulus
  // beside stiffnesses per area), and whose shared fields read other than stored
  // (M::as_read(set, geometry): the flat joint's stiffnesses from its modulus).
  static constexpr bool kCheck = requires(const Shared& p) { M::check(p); };
  static constexpr bool kAsRead = requires(const Shared& p, const ContactGeometry& g) { M::as_read(p, g); };
  // Models with a lane form of their law (M::force_lanes: four contacts at once, the same
  // bits as M::force; lanes.hpp): the loop hands it four ball-ball contacts at a time.
  static constexpr bool kHasLanes =
      requires(State* const (&s)[kLanes], const Shared* const (&p)[kLanes], const KinematicsLanes& k, LanesResult& r) {
        M::force_lanes(s, p, k, r);
      };
  // Checks a rule's values together (after each was checked alone: validate_values).
  static void check_values(std::span<const PropValue> values) {
    if constexpr (kCheck) {
      State s{};
      Shared p = shared_defaults();
      for (const auto& pv : values) write(s, p, pv.field, pv.v);
      M::check(p);
    }
  }

  std::string_view name() const override { return M::name; }
  // Every field: the shared ones first.
  static const std::vector<FieldInfo>& all_fields() {
    static const std::vector<FieldInfo> info = [] {
      std::vector<FieldInfo> v;
      if constexpr (kShared)
        for (const auto& f : M::shared_fields()) {
          v.push_back(f.info);
          v.back().shared = true;
        }
      for (const auto& f : M::fields()) v.push_back(f.info);
      if constexpr (kDerived)
        for (const auto& f : M::derived_fields()) v.push_back(f.info);
      if constexpr (kDashpot) {
        FieldInfo fd{"fd", "N", "dashpot force on piece 2, of the last force computation (0 without dashpots)",
                     FieldKind::Vector, false};
        fd.derived = true;
        v.push_back(fd);
      }
      return v;
    }();
    return info;
  }
  static std::size_t shared_count() {
    if constexpr (kShared) return M::shared_fields().size();
    else return 0;
  }
  // Fields held per contact or per set (the others are derived).
  static std::size_t stored_count() { return shared_count() + M::fields().size(); }
  const std::vector<FieldInfo>& fields() const override { return all_fields(); }

  std::uint32_t create(const ContactCommon& c, const ContactRule& rule, const InitContext& ic,
                       const PieceLookup& p1, const PieceLookup& p2) override {
    const auto& fs = all_fields();
    // the declared defaults, written once per model rather than field by field per contact
    static const State defaults = declared_defaults(M::fields());
    State s = defaults;
    Shared p = shared_defaults();
    std::bitset<kMaxFields> given;  // (no allocation per contact)
    for (const auto& pv : rule.values) {
      write(s, p, pv.field, pv.v);
      given[pv.field] = true;
    }
    for (std::size_t k = 0; k < fs.size(); ++k) {
      const auto& inf = fs[k];
      if (inf.inherit == Inherit::None || given[k]) continue;
      auto a = p1(inf.name), b = p2(inf.name);
      if (!a || !b) continue;
      double v = 0;
      switch (inf.inherit) {
        case Inherit::Series: v = (*a + *b) > 0 ? *a * *b / (*a + *b) : 0; break;
        case Inherit::Min: v = std::min(*a, *b); break;
        case Inherit::Mean: v = 0.5 * (*a + *b); break;
        case Inherit::None: break;
      }
      write(s, p, k, Vec3(v, 0, 0));
    }
    if constexpr (kShared) {
      M::init(s, p, ic);
      s.shared = intern(p);
    } else {
      M::init(s, ic);
    }
    state.push_back(std::move(s));
    common.push_back(c);
    if (!dashpot.empty()) dashpot.emplace_back(Vec3::Zero());
    return std::uint32_t(common.size() - 1);
  }

  void remove(std::uint32_t i) override {
    common[i] = common.back();
    common.pop_back();
    state[i] = std::move(state.back());
    state.pop_back();
    if (!dashpot.empty()) {
      dashpot[i] = dashpot.back();
      dashpot.pop_back();
    }
  }

  void permute(const std::vector<std::int32_t>& bb, const std::vector<std::int32_t>& bf) override {
    // In place: each swap puts one contact where it belongs (no second copy of the
    // contacts, nor an array of their places, at the memory peak).
    auto place = [&](const ContactCommon& c) {
      return std::size_t((c.type == ContactType::BallBall ? bb : bf)[c.pair]);
    };
    for (std::size_t k = 0; k < common.size(); ++k)
      for (std::size_t d = place(common[k]); d != k; d = place(common[k])) {
        // (two contacts on one pair, from a damaged file, would make this loop forever)
        if (d >= common.size() || place(common[d]) == d)
          throw Error("contacts: two contacts of ball " + std::to_string(common[k].id1) + " and piece " +
                      std::to_string(common[k].piece2) + " share one pair");
        std::swap(common[k], common[d]);
        std::swap(state[k], state[d]);
        if (!dashpot.empty()) std::swap(dashpot[k], dashpot[d]);
      }
  }

  bool persistent(std::uint32_t i) const override { return M::persistent(state[i]); }

  void compute(ForceContext& x) override {
    if (x.energy) loop<true>(x);
    else loop<false>(x);
  }

  double strain_energy(const Balls& B) const override {
    return det_sum<double>(size(), [&](std::size_t i) {
      const ContactGeometry g = geometry(std::uint32_t(i), B);
      if constexpr (kShared) return M::strain_energy(state[i], shared_of(std::uint32_t(i)), g);
      else return M::strain_energy(state[i], g);
    });
  }

  Vec3 get(std::uint32_t i, std::size_t k) const override {
    if (k >= stored_count())
      throw Error("contact field '" + std::string(all_fields()[k].name) + "' is derived: read with get_derived");
    Vec3 out = Vec3::Zero();
    if constexpr (kShared)
      if (k < shared_count()) {
        read_member(shared_of(i), M::shared_fields()[k].member, out);
        return out;
      }
    read_member(state[i], M::fields()[k - shared_count()].member, out);
    return out;
  }
  Vec3 get_derived(std::uint32_t i, std::size_t k, const Balls& B) const override {
    if constexpr (kAsRead)
      if (k < shared_count()) {
        Vec3 out = Vec3::Zero();
        read_member(M::as_read(shared_of(i), geometry(i, B)), M::shared_fields()[k].member, out);
        return out;
      }
    if (k < stored_count()) return get(i, k);
    if constexpr (kDerived)
      if (k < stored_count() + M::derived_fields().size())
        return M::derived_fields()[k - stored_count()].read(state[i], shared_of(i), geometry(i, B));
    return dashpot.empty() ? Vec3::Zero() : dashpot[i];  // fd
  }
  void set(std::uint32_t i, std::size_t k, const Vec3& v) override {
    const PropValue one{std::uint16_t(k), v};
    set_fields(i, {&one, 1});
  }
  void set_fields(std::uint32_t i, std::span<const PropValue> values) override {
    // (a restore calls this for every contact and field: the tables are looked up once)
    const std::size_t nshared = shared_count(), stored = stored_count();
    bool shared_changed = false;
    for (const auto& pv : values) {
      if (pv.field >= stored)
        throw Error("contact field '" + std::string(all_fields()[pv.field].name) +
                    "' follows from the contact's state and cannot be set");
      shared_changed = shared_changed || pv.field < nshared;
    }
    // (the contact's set is copied only when one of its fields changes)
    if (!shared_changed) {
      const auto& own = M::fields();
      for (const auto& pv : values) write_member(state[i], own[pv.field - nshared].member, pv.v);
      return;
    }
    Shared p = shared_of(i);
    for (const auto& pv : values)
      if (pv.field < nshared) write(state[i], p, pv.field, pv.v);
    if constexpr (kCheck) M::check(p);  // (before anything of the contact changes)
    for (const auto& pv : values)
      if (pv.field >= nshared) write(state[i], p, pv.field, pv.v);
    if constexpr (kShared) state[i].shared = intern(p);
  }
  bool can_bond() const override { return kBondable; }
  void bond(std::uint32_t i) override {
    if constexpr (kBondsWithShared) M::bond(state[i], shared_of(i));
    else if constexpr (kBondable) M::bond(state[i]);
  }
  void unbond(std::uint32_t i) override {
    if constexpr (requires(State& s, const Shared& p) { M::unbond(s, p); }) M::unbond(state[i], shared_of(i));
    else if constexpr (requires(State& s) { M::unbond(s); }) M::unbond(state[i]);
  }
  const std::vector<FieldInfo>& element_fields() const override {
    static const std::vector<FieldInfo> info = [] {
      std::vector<FieldInfo> v;
      if constexpr (kHasElements)
        for (const auto& f : M::element_fields()) v.push_back(f.info);
      if constexpr (kDerivedElements)
        for (const auto& f : M::derived_element_fields()) v.push_back(f.info);
      return v;
    }();
    return info;
  }
  std::size_t element_count(std::uint32_t i) const override {
    if constexpr (kHasElements) return state[i].el.size();
    else return 0;
  }
  Vec3 get_element(std::uint32_t i, std::size_t e, std::size_t k) const override {
    Vec3 out = Vec3::Zero();
    if constexpr (kHasElements) {
      if (k >= M::element_fields().size())
        throw Error("element field '" + std::string(element_fields()[k].name) +
                    "' is derived: read with get_derived_element");
      read_member(M::element(state[i], e), M::element_fields()[k].member, out);
    }
    return out;
  }
  Vec3 get_derived_element(std::uint32_t i, std::size_t e, std::size_t k, const Balls& B) const override {
    if constexpr (kDerivedElements) {
      const std::size_t stored = M::element_fields().size();
      if (k >= stored)
        return Vec3(M::derived_element_fields()[k - stored].get(state[i], shared_of(i), geometry(i, B), e), 0, 0);
    }
    return get_element(i, e, k);
  }
  void set_element(std::uint32_t i, std::size_t e, std::size_t k, const Vec3& v) override {
    if constexpr (kHasElements) {
      if (k >= M::element_fields().size())
        throw Error("element field '" + std::string(element_fields()[k].name) +
                    "' follows from the joint's state and cannot be set");
      typename M::Element el = M::element(state[i], e);
      write_member(el, M::element_fields()[k].member, v);
      M::set_element(state[i], e, el);
    }
  }
  void resize_elements(std::uint32_t i, std::size_t n) override {
    if constexpr (kHasElements) state[i].el.resize(n);
  }
  std::size_t state_bytes() const override {
    std::size_t n = held_bytes(state);
    if constexpr (kHasElements)
      for (const State& s : state) n += s.el.heap_bytes();
    return n;
  }
  std::size_t set_bytes() const override {
    if constexpr (kShared) return shared_.held_bytes();
    else return 0;
  }
  void resize(std::size_t n) override {
    common.resize(n);
    state.resize(n);  // (new contacts have the default shared set, 0)
    stiffness.resize(n);
    if (!dashpot.empty()) dashpot.resize(n);
  }

  std::vector<State> state;

 private:
  // The contact loop, with or without keeping the energy increments (without, the
  // inlined laws' energy arithmetic is dead code and drops out).
  template <bool kEnergy>
  void loop(ForceContext& x);
  // Contact i by the model's law; four contacts from `first` by its lane form, false
  // (nothing changed) where one of them needs the scalar law.
  template <bool kEnergy>
  void one(std::size_t i, ForceContext& x, std::vector<BondBreak>& mine, bool masses, bool keep_dashpot);
  bool four(std::size_t first, ForceContext& x);
  std::vector<std::vector<BondBreak>> sink_;  // per-thread failures of one compute
  // Contact i's gap of the last force computation and its pieces' radii, found by id
  // (after a deletion the pair lists wait for the next rebuild).
  ContactGeometry geometry(std::uint32_t i, const Balls& B) const {
    const ContactCommon& c = common[i];
    const double r1 = B.radius[B.slot(c.id1)];
    const double r2 = c.type == ContactType::BallBall ? B.radius[B.slot(c.piece2)] : 0;
    return {c.type, c.gap, r1, r2, c.normal};
  }
  // Whether any set has dashpots (then the loop keeps their forces; a set no contact uses
  // any more counts until the table is compacted). Sets are only ever added, or dropped
  // by a compaction: only the sets added since the last call are looked at.
  bool dashpots_used() {
    if constexpr (kDashpot)
      for (; dashpot_sets_seen_ < shared_.size(); ++dashpot_sets_seen_)
        dashpot_sets_ = dashpot_sets_ || M::dashpot(shared_[std::uint32_t(dashpot_sets_seen_)]);
    return dashpot_sets_;
  }
  std::size_t dashpot_sets_seen_ = 0;  // (reset by a compaction)
  bool dashpot_sets_ = false;
  // The loop waits on the second ball's data (its slot is anywhere in the arrays; the
  // first ball's follow the contact order): start those loads kAhead contacts early.
  static constexpr std::size_t kAhead = 8;
  static void prefetch_pieces(const ContactCommon& c, const ForceContext& x, bool masses) {
    if (c.type != ContactType::BallBall) return;
    const std::uint32_t b = x.bb.b[c.pair];
    __builtin_prefetch(&x.balls.pos[b]);
    __builtin_prefetch(&x.balls.vel[b]);
    __builtin_prefetch(&x.balls.spin[b]);
    __builtin_prefetch(&x.balls.radius[b]);
    if (masses) __builtin_prefetch(&x.balls.density[b]);  // (the mass follows from it and the radius)
  }
  template <class S>
  static S declared_defaults(const std::vector<Field<S>>& fs) {
    S d{};
    for (const auto& f : fs)
      if (f.info.property) write_member(d, f.member, Vec3(f.info.def, 0, 0));
    return d;
  }
  static const Shared& shared_defaults() {
    static const Shared d = [] {
      if constexpr (kShared) return declared_defaults(M::shared_fields());
      else return Shared{};
    }();
    return d;
  }
  // Field k of a contact whose state is s and whose shared set is p.
  static void write(State& s, Shared& p, std::size_t k, const Vec3& v) {
    if constexpr (kShared)
      if (k < shared_count()) return write_member(p, M::shared_fields()[k].member, v);
    write_member(s, M::fields()[k - shared_count()].member, v);
  }
  // The index of set p, dropping unused sets first once they outnumber the contacts
  // (a scatter that gives every contact its own set leaves one stale set per contact).
  std::uint32_t intern(const Shared& p) {
    if constexpr (kShared) {
      if (shared_.size() > 2 * state.size() + 64) {
        shared_.compact(state.size(), [&](std::size_t i) -> std::uint32_t& { return state[i].shared; });
        dashpot_sets_seen_ = 0, dashpot_sets_ = false;
      }
      return shared_.intern(p);
    } else {
      return 0;
    }
  }
  const Shared& shared_of(std::uint32_t i) const {
    if constexpr (kShared) return shared_[state[i].shared];
    else return shared_defaults();
  }
  std::conditional_t<kShared, PropertyTable<Shared>, Unshared> shared_{make_table()};
  static auto make_table() {
    if constexpr (kShared) return PropertyTable<Shared>(shared_defaults());
    else return Unshared{};
  }
};

template <class M>
template <bool kEnergy>
[[gnu::flatten]] void ContactGroup<M>::loop(ForceContext& x) {
  const std::size_t n = common.size();
  stiffness.resize(n);
  de_slip.resize(kEnergy ? n : 0);
  de_dashpot.resize(kEnergy ? n : 0);
  const bool keep_dashpot = dashpots_used();
  // Only the dashpots use the pieces' masses: without them the loop leaves the density
  // column alone (the masses are NaN, so a law that read them would show at once).
  const bool masses = keep_dashpot;
  if (keep_dashpot) dashpot.resize(n);
  else dashpot = std::vector<Vec3>();  // (frees it: `= {}` would keep the capacity)
  // Failures go to per-thread lists, concatenated in thread order afterwards: with the
  // static schedule each thread owns one ascending block, so the result is in contact
  // order whatever the thread count.
  sink_.resize(std::size_t(omp_get_max_threads()));
  for (auto& v : sink_) v.clear();
  auto& sink = sink_;
  // Four at a time where the model has a lane form and the contacts its common case
  // (the scalar law takes the rest, lane by lane the same bits: the thread count does not
  // matter, nor which contacts share a batch).
  const bool lanes = kHasLanes && !kEnergy && !keep_dashpot && !x.cell.any;
  const std::size_t width = lanes ? kLanes : 1, batches = (n + width - 1) / width;
#pragma omp parallel
  {
    auto& mine = sink[omp_get_thread_num()];
#pragma omp for schedule(static)
    for (std::size_t g = 0; g < batches; ++g) {
      const std::size_t first = g * width, end = std::min(n, first + width);
      if constexpr (kHasLanes)
        if (lanes && end - first == kLanes && four(first, x)) continue;
      for (std::size_t i = first; i < end; ++i) one<kEnergy>(i, x, mine, masses, keep_dashpot);
    }
  }
  breaks.clear();
  for (const auto& part : sink) breaks.insert(breaks.end(), part.begin(), part.end());
}

template <class M>
template <bool kEnergy>
[[gnu::always_inline]] inline void ContactGroup<M>::one(std::size_t i, ForceContext& x,
                                                        std::vector<BondBreak>& mine, bool masses,
                                                        bool keep_dashpot) {
  const std::size_t n = common.size();
  const Balls& B = x.balls;
  if (i + kAhead < n) prefetch_pieces(common[i + kAhead], x, masses);
  ContactCommon& cc = common[i];
  const std::uint32_t p = cc.pair;
  Kinematics k;
  k.m1 = k.m2 = std::numeric_limits<double>::quiet_NaN();
  Vec3 v1c, v2c;
  if (cc.type == ContactType::BallBall) {
    const std::uint32_t a = x.bb.a[p], b = x.bb.b[p];
    Vec3 xb = B.pos[b];  // piece 2, or its image nearest to piece 1
    if (x.cell.any) xb += x.cell.image_shift(xb - B.pos[a]);
    const Vec3 d = xb - B.pos[a];
    const double dist = d.norm();
    k.n = dist > 0 ? Vec3(d * (1 / dist)) : cc.normal;
    k.gap = dist - B.radius[a] - B.radius[b];
    k.point = contact_point(B.pos[a], B.radius[a], k.n, k.gap);
    v1c = B.vel[a] + B.spin[a].cross(k.point - B.pos[a]);
    v2c = B.vel[b] + B.spin[b].cross(k.point - xb);
    k.wrel = B.spin[b] - B.spin[a];
    k.wmean = 0.5 * (B.spin[a] + B.spin[b]);
    k.r1 = B.radius[a];
    k.r2 = B.radius[b];
    if (masses) k.m1 = B.mass(a), k.m2 = B.mass(b);
  } else {
    const std::uint32_t s = x.bf.ball[p];
    const Wall& w = x.walls[x.bf.wall[p]];
    const Vec3 d = x.bf.closest[p] - B.pos[s];
    const double dist = d.norm();
    k.n = dist > 0 ? Vec3(d * (1 / dist)) : cc.normal;
    k.gap = dist - B.radius[s];
    k.point = contact_point(B.pos[s], B.radius[s], k.n, k.gap);
    v1c = B.vel[s] + B.spin[s].cross(k.point - B.pos[s]);
    v2c = w.velocity_at(k.point);
    k.wrel = w.spin - B.spin[s];
    k.wmean = 0.5 * (w.spin + B.spin[s]);
    k.r1 = B.radius[s];
    k.r2 = 0;
    if (masses) k.m1 = B.mass(s), k.m2 = kInf;
  }
  k.type = cc.type;
  k.vrel = v2c - v1c;
  k.dt = x.dt;
  k.first = cc.fresh;
  k.n_old = cc.normal;
  ForceResult out;
  const std::size_t before = mine.size();
  out.breaks = &mine;
  if constexpr (kShared) M::force(state[i], shared_[state[i].shared], k, out);
  else M::force(state[i], k, out);
  for (std::size_t b = before; b < mine.size(); ++b) mine[b].contact = std::uint32_t(i);
  // (other models' pairs keep the 0 their contact was created with: no store per step)
  if constexpr (kBondable)
    (cc.type == ContactType::BallBall ? x.bb.persistent : x.bf.persistent)[p] = M::persistent(state[i]);
  cc.fresh = false;
  cc.normal = k.n;
  cc.gap = float(k.gap);
  cc.force = out.force;
  cc.moment = out.moment;
  // (with a fixed step the division and rounding of `of` would be a tenth of the
  // linear loop, for numbers no one reads)
  if (x.stiffness || cc.type != ContactType::BallBall)
    stiffness[i] = ContactStiffness::of(out.k_tran, out.k_shear, out.k_rot);
  if constexpr (kEnergy) {
    de_slip[i] = out.de_slip;
    de_dashpot[i] = out.de_dashpot;
  }
  cc.slip_changed = out.slip_changed;
  if constexpr (kDashpot)
    if (keep_dashpot) dashpot[i] = out.dashpot;
}

template <class M>
[[gnu::always_inline]] inline bool ContactGroup<M>::four(std::size_t first, ForceContext& x) {
  if constexpr (kHasLanes) {
    const std::size_t n = common.size();
    const Balls& B = x.balls;
    std::uint32_t a[kLanes], b[kLanes];
    for (std::size_t l = 0; l < kLanes; ++l) {
      const ContactCommon& cc = common[first + l];
      if (cc.type != ContactType::BallBall || cc.fresh) return false;
      a[l] = x.bb.a[cc.pair], b[l] = x.bb.b[cc.pair];
      if (first + kAhead + l < n) prefetch_pieces(common[first + kAhead + l], x, false);
    }
    // the scalar loop's kinematics, lane by lane
    const V4 xa = gather(B.pos, a), xb = gather(B.pos, b);
    const D4 ra = gather(B.radius, a), rb = gather(B.radius, b);
    const V4 d = xb - xa;
    const D4 dist = sqrt4(dot(d, d));
    if (any(~(dist > 0))) return false;
    KinematicsLanes k;
    k.n = d * (1 / dist);
    k.gap = dist - ra - rb;
    k.point = xa + (ra + 0.5 * k.gap) * k.n;
    const V4 wa = gather(B.spin, a), wb = gather(B.spin, b);
    const V4 v1c = gather(B.vel, a) + cross(wa, k.point - xa), v2c = gather(B.vel, b) + cross(wb, k.point - xb);
    k.wrel = wb - wa;
    k.wmean = 0.5 * (wa + wb);
    k.vrel = v2c - v1c;
    k.r1 = ra, k.r2 = rb;
    k.dt = x.dt;
    k.n_old = gather(common[first].normal, common[first + 1].normal, common[first + 2].normal,
                     common[first + 3].normal);
    State* s[kLanes];
    const Shared* p[kLanes];
    for (std::size_t l = 0; l < kLanes; ++l) s[l] = &state[first + l], p[l] = &shared_of(std::uint32_t(first + l));
    LanesResult out;
    if (!M::force_lanes(s, p, k, out)) return false;
    for (std::size_t l = 0; l < kLanes; ++l) {
      ContactCommon& cc = common[first + l];
      if constexpr (kBondable) x.bb.persistent[cc.pair] = M::persistent(state[first + l]);
      cc.normal = lane(k.n, l);
      cc.gap = float(k.gap[l]);
      cc.force = lane(out.force, l);
      cc.moment = lane(out.moment, l);
      if (x.stiffness) stiffness[first + l] = ContactStiffness::of(out.k_tran[l], out.k_shear[l], out.k_rot[l]);
      cc.slip_changed = out.slip_changed[l] != 0;
    }
    return true;
  } else {
    return false;
  }
}

// The registry: every contact model, by name, with its declarations.
struct ModelEntry {
  std::string_view name;
  std::string_view doc;
  std::vector<FieldInfo> fields;
  std::vector<FieldInfo> element_fields;  // empty for a model without elements
  std::function<std::unique_ptr<ContactGroupBase>()> make;
  std::size_t state_bytes, declared_bytes;
  void (*check_values)(std::span<const PropValue> values);  // a rule's values together
};
const std::vector<ModelEntry>& contact_models();
// Index of a model by name; an unknown name is an error with close matches.
std::uint8_t model_index(std::string_view name);
// Index of a field of a model by name, or an error with close matches.
std::size_t field_index(std::uint8_t model, std::string_view field);
// Index of `name` among `fields`, or an error "unknown <what> '<name>' for <where>" with
// close matches.
std::size_t field_index(const std::vector<FieldInfo>& fields, std::string_view name, std::string_view what,
                        std::string_view where);

}  // namespace talus
