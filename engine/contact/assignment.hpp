#pragma once
// Contact-model assignment: a default per contact type plus ordered rules (contact type,
// groups of the two pieces). The first rule that matches a new contact chooses its model,
// its property values and its creation gap (a positive gap creates contacts between
// near neighbours before they touch, so bonds can be installed there).
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "contact/contact.hpp"
#include "core/groups.hpp"

namespace talus {

struct PropValue {
  std::uint16_t field = 0;  // index into the model's fields
  Vec3 v = Vec3::Zero();    // Real and Int use v[0]
};

struct ContactRule {
  std::string name;
  int type = -1;             // -1: any contact type
  GroupMask g1 = 0, g2 = 0;  // 0: any piece
  std::uint8_t model = 0;    // index into contact_models()
  std::vector<PropValue> values;
  double gap = 0;            // creation gap
  bool matches(ContactType t, GroupMask a, GroupMask b) const {
    if (type >= 0 && type != int(t)) return false;
    auto has = [](GroupMask want, GroupMask got) { return want == 0 || (want & got) != 0; };
    return (has(g1, a) && has(g2, b)) || (has(g1, b) && has(g2, a));
  }
};

// A value as given by a user: a name and a number or a vector.
struct NamedValue {
  std::string name;
  Vec3 v;
  bool vector = false;
  NamedValue(std::string n, double x) : name(std::move(n)), v(x, 0, 0) {}
  NamedValue(std::string n, const Vec3& x) : name(std::move(n)), v(x), vector(true) {}
};

// Checks names, kinds and ranges against the model's declarations (unknown names get an
// error with close matches) and returns the validated values.
std::vector<PropValue> validate_values(std::uint8_t model, const std::vector<NamedValue>& in);

class Assignment {
 public:
  Assignment();
  // Sets the default for a contact type.
  void set_default(ContactType t, std::string_view model, const std::vector<NamedValue>& values,
                   double gap = 0);
  // Appends a rule (checked after the earlier ones).
  void add_rule(ContactRule r) { rules_.push_back(std::move(r)); }
  ContactRule make_rule(std::string name, int type, GroupMask g1, GroupMask g2,
                        std::string_view model, const std::vector<NamedValue>& values,
                        double gap = 0) const;
  void clear_rules() { rules_.clear(); }

  std::uint16_t match(ContactType t, GroupMask a, GroupMask b) const {
    for (std::size_t i = 0; i < rules_.size(); ++i)
      if (rules_[i].matches(t, a, b)) return std::uint16_t(i);
    return std::uint16_t(kDefaultRuleBase + int(t));
  }
  const ContactRule& rule(std::uint16_t k) const {
    return k >= kDefaultRuleBase ? defaults_[k - kDefaultRuleBase] : rules_[k];
  }
  double max_gap() const;
  const std::vector<ContactRule>& rules() const { return rules_; }
  const ContactRule& default_rule(ContactType t) const { return defaults_[int(t)]; }
  void set_default_rule(ContactType t, ContactRule r) { defaults_[int(t)] = std::move(r); }

 private:
  ContactRule defaults_[kContactTypes];
  std::vector<ContactRule> rules_;
};

}  // namespace talus
