#include "contact/assignment.hpp"

#include <cmath>

#include "contact/contact_group.hpp"
#include "core/error.hpp"

namespace talus {

std::vector<PropValue> validate_values(std::uint8_t model, const std::vector<NamedValue>& in) {
  const ModelEntry& me = contact_models()[model];
  std::vector<PropValue> out;
  for (const auto& nv : in) {
    const std::size_t k = field_index(model, nv.name);
    const FieldInfo& f = me.fields[k];
    const std::string obj = "contact model " + std::string(me.name);
    if (!f.property)
      throw Error(obj + ": '" + nv.name + "' is " +
                  (f.derived ? "computed from the contact's state" : "a state variable") + " and cannot be set");
    if ((f.kind == FieldKind::Vector) != nv.vector)
      throw Error(obj + ": property '" + nv.name + "' takes " +
                  (f.kind == FieldKind::Vector ? "a vector" : "a number"));
    if (f.kind == FieldKind::Vector) {
      require_finite(obj, nv.name, nv.v);
    } else {
      require_range(obj, nv.name, nv.v[0], f.lo, f.hi);
      if (f.kind == FieldKind::Int && nv.v[0] != std::floor(nv.v[0]))
        throw Error(obj + ": property '" + nv.name + "' takes a whole number, got " +
                    format_value(nv.v[0]));
    }
    bool replaced = false;
    for (auto& pv : out)
      if (pv.field == k) pv.v = nv.v, replaced = true;
    if (!replaced) out.push_back({std::uint16_t(k), nv.v});
  }
  me.check_values(out);
  return out;
}

Assignment::Assignment() {
  for (int t = 0; t < kContactTypes; ++t) {
    defaults_[t].name = t == 0 ? "default ball-ball" : "default ball-facet";
    defaults_[t].type = t;
    defaults_[t].model = model_index("linear");
  }
}

ContactRule Assignment::make_rule(std::string name, int type, GroupMask g1, GroupMask g2,
                                  std::string_view model, const std::vector<NamedValue>& values,
                                  double gap) const {
  ContactRule r;
  r.name = std::move(name);
  if (type < -1 || type >= kContactTypes)
    throw Error("contact rule '" + r.name + "': invalid contact type " + std::to_string(type));
  r.type = type;
  r.g1 = g1;
  r.g2 = g2;
  r.model = model_index(model);
  r.values = validate_values(r.model, values);
  require_finite("contact rule '" + r.name + "'", "gap", gap);
  r.gap = gap;
  return r;
}

void Assignment::set_default(ContactType t, std::string_view model,
                             const std::vector<NamedValue>& values, double gap) {
  defaults_[int(t)] = make_rule(defaults_[int(t)].name, int(t), 0, 0, model, values, gap);
}

double Assignment::max_gap() const {
  double g = 0;
  for (const auto& d : defaults_) g = std::max(g, d.gap);
  for (const auto& r : rules_) g = std::max(g, r.gap);
  return g;
}

}  // namespace talus
