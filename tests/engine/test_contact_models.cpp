// The contact-model registry: every State byte is declared (so checkpoints and the Lua
// binding see all of it), names are unique, defaults lie in their ranges.
#include <doctest/doctest.h>

#include <set>
#include <string>

#include "contact/contact_group.hpp"
#include "support.hpp"

using namespace talus;
using talus::test::contains;
using talus::test::error_of;

TEST_CASE("every contact model declares all of its state, with valid defaults") {
  const auto& models = contact_models();
  REQUIRE(models.size() >= 3);
  std::set<std::string> names;
  for (const auto& m : models) {
    CAPTURE(m.name);
    CHECK(names.insert(std::string(m.name)).second);
    CHECK(m.state_bytes == m.declared_bytes);
    std::set<std::string> fields;
    for (const auto& f : m.fields) {
      CAPTURE(f.name);
      CHECK(fields.insert(std::string(f.name)).second);
      CHECK(!f.doc.empty());
      CHECK(!f.unit.empty());
      if (f.property) {
        CHECK(f.def >= f.lo);
        CHECK(f.def <= f.hi);
      }
    }
    CHECK(model_index(m.name) < models.size());
  }
}

TEST_CASE("rrlinear and linearpbond extend linear: the linear fields mean the same") {
  const auto& lin = contact_models()[model_index("linear")];
  for (const char* name : {"rrlinear", "linearpbond"}) {
    CAPTURE(name);
    const std::uint8_t model = model_index(name);
    const auto& ext = contact_models()[model];
    for (const FieldInfo& f : lin.fields) {
      CAPTURE(f.name);
      const FieldInfo& g = ext.fields[field_index(model, f.name)];
      CHECK(g.unit == f.unit);
      CHECK(g.doc == f.doc);
      CHECK(g.kind == f.kind);
      CHECK(g.property == f.property);
      CHECK(g.def == f.def);
      CHECK(g.inherit == f.inherit);
    }
  }
}

TEST_CASE("reordering a model's contacts moves each contact's state and elements with it") {
  // Rebuilds sort contacts into pair order; a contact must keep its history (and a flat
  // joint its elements) wherever it lands. order: a 4-cycle, a fixed point, a 2-cycle.
  const std::vector<std::uint32_t> order = {3, 0, 1, 2, 4, 6, 5};
  for (const char* name : {"linear", "flatjoint"}) {
    CAPTURE(name);
    const std::uint8_t model = model_index(name);
    auto G = contact_models()[model].make();
    ContactRule rule;
    rule.model = model;
    const InitContext ic{1e-3, 1e-3, 1e-5, 1e-5, ContactType::BallBall};
    const PieceLookup none = [](std::string_view) { return std::optional<double>(); };
    const bool joint = std::string(name) == "flatjoint";
    const std::size_t marker = field_index(model, joint ? "fj_gap" : "fn");
    // the element's shear force: stored, two components in the joint's frame
    const std::size_t fs = joint ? field_index(G->element_fields(), "fs", "element field", name) : 0;
    // contact i holds pair i; the new place of the contact at order[k] is k (contacts 4
    // and 6 are ball-facet ones)
    std::vector<std::int32_t> bb(order.size(), kNoContact), bf(order.size(), kNoContact);
    for (std::uint32_t k = 0; k < order.size(); ++k) {
      const bool facet = order[k] == 4 || order[k] == 6;
      (facet ? bf : bb)[order[k]] = std::int32_t(k);
    }
    for (std::uint32_t i = 0; i < order.size(); ++i) {
      ContactCommon c;
      c.id1 = 10 + i;
      c.piece2 = 100 + i;
      c.pair = i;
      c.type = i == 4 || i == 6 ? ContactType::BallFacet : ContactType::BallBall;
      REQUIRE(G->create(c, rule, ic, none, none) == i);
      G->set(i, marker, Vec3(0.5 + i, 0, 0));
      if (joint) {
        G->resize_elements(i, i + 1);
        G->set_element(i, i, fs, Vec3(7.0 + i, 0, 0));  // the last element's
      }
    }
    G->permute(bb, bf);
    REQUIRE(G->size() == order.size());
    for (std::uint32_t k = 0; k < order.size(); ++k) {
      CAPTURE(k);
      CHECK(G->common[k].id1 == 10 + order[k]);
      CHECK(G->common[k].piece2 == 100 + order[k]);
      CHECK(G->get(k, marker)[0] == 0.5 + order[k]);
      if (joint) {
        REQUIRE(G->element_count(k) == order[k] + 1);
        CHECK(G->get_element(k, order[k], fs)[0] == 7.0 + order[k]);
      }
    }
    if (!joint) continue;
    // A joint's first three elements live in its state, more on the heap: shrinking
    // across that limit keeps the leading elements, and removing a contact moves the
    // last one (with its elements) into the hole.
    const std::uint32_t big = 0;  // holds the contact of order[0] = 3: four elements
    G->set_element(big, 1, fs, Vec3(-2.5, 0, 0));
    G->resize_elements(big, 2);
    REQUIRE(G->element_count(big) == 2);
    CHECK(G->get_element(big, 1, fs)[0] == -2.5);
    G->resize_elements(big, 5);
    CHECK(G->get_element(big, 1, fs)[0] == -2.5);
    CHECK(G->get_element(big, 4, fs)[0] == 0.0);
    G->set_element(big, 4, fs, Vec3(1.5, -0.5, 0));
    CHECK(G->get_element(big, 4, fs) == Vec3(1.5, -0.5, 0));
    const std::uint32_t last = std::uint32_t(G->size() - 1);
    const std::size_t moved = G->element_count(last);
    const double last_fs = G->get_element(last, moved - 1, fs)[0];
    G->remove(big);
    REQUIRE(G->element_count(big) == moved);
    CHECK(G->get_element(big, moved - 1, fs)[0] == last_fs);
  }
}

TEST_CASE("a flat joint's element state and slip flag share a byte: each reads back, bad values are refused") {
  const std::uint8_t model = model_index("flatjoint");
  auto G = contact_models()[model].make();
  ContactRule rule;
  rule.model = model;
  const InitContext ic{1e-3, 1e-3, 1e-5, 1e-5, ContactType::BallBall};
  const PieceLookup none = [](std::string_view) { return std::optional<double>(); };
  REQUIRE(G->create(ContactCommon{}, rule, ic, none, none) == 0);
  const auto& ef = G->element_fields();
  const std::size_t state = field_index(ef, "state", "element field", "flatjoint"),
                    slip = field_index(ef, "slip", "element field", "flatjoint"),
                    fs = field_index(ef, "fs", "element field", "flatjoint");
  for (std::size_t n : {3, 8}) {  // inside the joint, and on the heap
    CAPTURE(n);
    G->resize_elements(0, n);
    for (std::size_t e = 0; e < n; ++e) {
      G->set_element(0, e, state, Vec3(double(e % 4), 0, 0));
      G->set_element(0, e, slip, Vec3(double(e % 2), 0, 0));
      G->set_element(0, e, fs, Vec3(0.25 * double(e), -1.0 * double(e), 0));
    }
    for (std::size_t e = 0; e < n; ++e) {
      CAPTURE(e);
      CHECK(G->get_element(0, e, state)[0] == double(e % 4));
      CHECK(G->get_element(0, e, slip)[0] == double(e % 2));
      CHECK(G->get_element(0, e, fs) == Vec3(0.25 * double(e), -1.0 * double(e), 0));
    }
    CHECK(contains(error_of([&] { G->set_element(0, 1, state, Vec3(4, 0, 0)); }), "element state 4"));
    CHECK(contains(error_of([&] { G->set_element(0, 1, slip, Vec3(2, 0, 0)); }), "slip flag 2"));
    CHECK(G->get_element(0, 1, state)[0] == 1.0);  // unchanged by the refused writes
    CHECK(G->get_element(0, 1, slip)[0] == 1.0);
  }
}

TEST_CASE("a flat joint's shared properties change for that joint alone, and survive compaction") {
  // Joints made by one rule share one property set; setting a property on one joint
  // gives it a set of its own. Giving every joint its own value (a scatter) many times
  // over leaves stale sets behind, which the group drops; each joint keeps its values.
  const std::uint8_t model = model_index("flatjoint");
  auto G = contact_models()[model].make();
  ContactRule rule;
  rule.model = model;
  rule.values = validate_values(model, {{"fj_ten", 2e6}, {"fj_coh", 3e7}, {"fj_emod", 1e9}});
  const InitContext ic{1e-3, 2e-3, 1e-5, 8e-5, ContactType::BallBall};
  const PieceLookup none = [](std::string_view) { return std::optional<double>(); };
  const std::uint32_t n = 300;
  for (std::uint32_t i = 0; i < n; ++i) REQUIRE(G->create(ContactCommon{}, rule, ic, none, none) == i);
  const std::size_t ten = field_index(model, "fj_ten"), coh = field_index(model, "fj_coh"),
                    kn = field_index(model, "fj_kn");
  G->set(7, ten, Vec3(5e6, 0, 0));
  CHECK(G->get(7, ten)[0] == 5e6);
  CHECK(G->get(6, ten)[0] == 2e6);
  CHECK(G->get(8, ten)[0] == 2e6);
  CHECK(G->get(7, coh)[0] == 3e7);
  // with fj_emod the set holds no stiffness per area (a read computes it from the radii:
  // test_flatjoint.lua), and giving one beside the modulus is refused, the joint untouched
  CHECK(G->get(7, kn)[0] == 0);
  CHECK_THROWS_WITH_AS(G->set(7, kn, Vec3(1e12, 0, 0)), doctest::Contains("either as a modulus"), Error);
  CHECK(G->get(7, kn)[0] == 0);
  CHECK(G->get(7, ten)[0] == 5e6);
  CHECK_THROWS_WITH_AS(validate_values(model, {{"fj_emod", 1e9}, {"fj_ks", 1e12}}),
                       doctest::Contains("fj_emod 1e+09 with fj_kn 0 and fj_ks 1e+12"), Error);
  for (int round = 0; round < 5; ++round)
    for (std::uint32_t i = 0; i < n; ++i) G->set(i, ten, Vec3(1e6 + 1000.0 * i + round, 0, 0));
  for (std::uint32_t i = 0; i < n; ++i) {
    CAPTURE(i);
    CHECK(G->get(i, ten)[0] == 1e6 + 1000.0 * i + 4);
    CHECK(G->get(i, coh)[0] == 3e7);
  }
}
