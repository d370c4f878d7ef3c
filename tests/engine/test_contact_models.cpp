// The contact-model registry: every State byte is declared (so checkpoints and the Lua
// binding see all of it), names are unique, defaults lie in their ranges.
#include <doctest/doctest.h>

#include <set>
#include <string>

#include "contact/contact_group.hpp"

using namespace talus;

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

TEST_CASE("rrlinear extends linear: the linear properties mean the same") {
  const auto& lin = contact_models()[model_index("linear")];
  const auto& rr = contact_models()[model_index("rrlinear")];
  for (std::size_t k = 0; k < lin.fields.size(); ++k) CHECK(rr.fields[k].name == lin.fields[k].name);
}
