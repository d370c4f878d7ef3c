// The contact-model registry. Adding a model: write its file, add one line here.
#include "contact/contact_group.hpp"
#include "contact/flatjoint.hpp"
#include "contact/hertz.hpp"
#include "contact/linear.hpp"
#include "contact/linearpbond.hpp"
#include "contact/rrlinear.hpp"
#include "core/error.hpp"
#include "core/suggest.hpp"

namespace talus {

// Each model's contact loop is compiled in the model's own file (beside its force law).
extern template class ContactGroup<LinearModel>;
extern template class ContactGroup<HertzModel>;
extern template class ContactGroup<RRLinearModel>;
extern template class ContactGroup<LinearPBondModel>;
extern template class ContactGroup<FlatJointModel>;

namespace {
template <class M>
ModelEntry entry() {
  std::vector<FieldInfo> info = ContactGroup<M>::all_fields(), element_info;
  std::size_t bytes = sizeof(typename M::State), declared = declared_bytes(M::fields());
  // Models with shared property sets: the set's declarations must cover it, and the
  // contact's index of its set is not a field.
  if constexpr (ContactGroup<M>::kShared) {
    bytes -= sizeof(std::declval<typename M::State>().shared);
    if (sizeof(typename M::Shared) != declared_bytes(M::shared_fields())) declared = ~std::size_t{0};
  }
  // Models with elements keep them in a container member, `el`; the elements' own
  // declarations must cover the element struct.
  if constexpr (ContactGroup<M>::kHasElements) {
    for (const auto& f : M::element_fields()) element_info.push_back(f.info);
    // (the bytes it uses: a member after it may sit in the rest of its size)
    bytes -= decltype(std::declval<typename M::State>().el)::kDataBytes;
    if (sizeof(typename M::Element) != declared_bytes(M::element_fields())) declared = ~std::size_t{0};
  }
  if constexpr (ContactGroup<M>::kDerivedElements)
    for (const auto& f : M::derived_element_fields()) element_info.push_back(f.info);
  return {M::name, M::doc, info, element_info, [] { return std::make_unique<ContactGroup<M>>(); },
          bytes, declared, &ContactGroup<M>::check_values};
}
}  // namespace

const std::vector<ModelEntry>& contact_models() {
  static const std::vector<ModelEntry> models = {
      entry<LinearModel>(),
      entry<HertzModel>(),
      entry<RRLinearModel>(),
      entry<LinearPBondModel>(),
      entry<FlatJointModel>(),
  };
  return models;
}

std::uint8_t model_index(std::string_view name) {
  const auto& ms = contact_models();
  std::vector<std::string> names;
  for (std::size_t i = 0; i < ms.size(); ++i) {
    if (ms[i].name == name) return std::uint8_t(i);
    names.emplace_back(ms[i].name);
  }
  throw_unknown("contact model", name, "", names);
}

std::size_t field_index(const std::vector<FieldInfo>& fields, std::string_view name, std::string_view what,
                        std::string_view where) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (fields[i].name == name) return i;
    names.emplace_back(fields[i].name);
  }
  throw_unknown(what, name, where, names);
}

std::size_t field_index(std::uint8_t model, std::string_view field) {
  return field_index(contact_models()[model].fields, field, "property", contact_models()[model].name);
}

}  // namespace talus
