#pragma once
// One declaration per contact-model field. A field is either a property (set by the user
// through assignment rules, with a default and an allowed range) or an internal state
// variable (read-only: forces, slip flags, accumulated energies). The Lua bindings, the
// checkpoint layout and the generated reference docs all read these declarations.
#include <array>
#include <concepts>
#include <cstdint>
#include <string_view>
#include <variant>
#include <vector>

#include "contact/model_api.hpp"
#include "core/vec.hpp"

namespace talus {

enum class FieldKind : std::uint8_t { Real, Int, Vector };

// How a property is inherited from the two pieces when a rule does not set it.
enum class Inherit : std::uint8_t { None, Series, Min, Mean };

struct FieldInfo {
  std::string_view name;
  std::string_view unit;
  std::string_view doc;
  FieldKind kind = FieldKind::Real;
  bool property = true;  // false: internal state, read-only
  double def = 0, lo = -kInf, hi = kInf;
  Inherit inherit = Inherit::None;
  bool derived = false;  // follows from the stored state: computed when read, not stored or saved
  bool shared = false;   // held in the contact's shared property set (property_table.hpp)
};

// The value type of a pointer to member.
template <class M>
struct member_type;
template <class T, class C>
struct member_type<T C::*> {
  using type = T;
};

// Two components in a contact's own frame (a flat-joint element's shear force): a
// vector field whose third component is zero, stored in 16 bytes.
using InPlane = std::array<double, 2>;

template <class S>
struct Field {
  FieldInfo info;
  // (32-bit integers where a model packs two into 8 bytes)
  std::variant<double S::*, std::int64_t S::*, std::int32_t S::*, Vec3 S::*, InPlane S::*> member;
};

// Builders that keep each model's declaration table short and readable.
template <class S>
Field<S> prop(double S::*m, std::string_view name, std::string_view unit, double def,
              double lo, double hi, std::string_view doc, Inherit inh = Inherit::None) {
  return {{name, unit, doc, FieldKind::Real, true, def, lo, hi, inh}, m};
}
template <class S, std::integral I>
Field<S> prop_int(I S::*m, std::string_view name, double def, double lo, double hi,
                  std::string_view doc) {
  return {{name, "-", doc, FieldKind::Int, true, def, lo, hi, Inherit::None}, m};
}
template <class S>
Field<S> state(double S::*m, std::string_view name, std::string_view unit,
               std::string_view doc) {
  return {{name, unit, doc, FieldKind::Real, false, 0, -kInf, kInf, Inherit::None}, m};
}
template <class S, std::integral I>
Field<S> state_int(I S::*m, std::string_view name, std::string_view doc) {
  return {{name, "-", doc, FieldKind::Int, false, 0, -kInf, kInf, Inherit::None}, m};
}
template <class S, class V>
  requires std::same_as<V, Vec3> || std::same_as<V, InPlane>
Field<S> state_vec(V S::*m, std::string_view name, std::string_view unit,
                   std::string_view doc) {
  return {{name, unit, doc, FieldKind::Vector, false, 0, -kInf, kInf, Inherit::None}, m};
}

// A read-only field that follows from a contact's stored state (state S, shared set P)
// and its geometry (the pieces' radii, the normal): computed when read, so it costs no
// memory per contact. A number (or count) has `get`, a vector `get_vector`.
template <class S, class P>
struct DerivedField {
  FieldInfo info;
  double (*get)(const S& s, const P& p, const ContactGeometry& g) = nullptr;
  Vec3 (*get_vector)(const S& s, const P& p, const ContactGeometry& g) = nullptr;
  Vec3 read(const S& s, const P& p, const ContactGeometry& g) const {
    return get_vector ? get_vector(s, p, g) : Vec3(get(s, p, g), 0, 0);
  }
};
template <class S, class P>
DerivedField<S, P> derived_field(std::string_view name, std::string_view unit, std::string_view doc,
                                 double (*get)(const S&, const P&, const ContactGeometry&),
                                 FieldKind kind = FieldKind::Real) {
  FieldInfo info{name, unit, doc, kind, false, 0, -kInf, kInf, Inherit::None};
  info.derived = true;
  return {info, get, nullptr};
}
template <class S, class P>
DerivedField<S, P> derived_vector(std::string_view name, std::string_view unit, std::string_view doc,
                                  Vec3 (*get)(const S&, const P&, const ContactGeometry&)) {
  FieldInfo info{name, unit, doc, FieldKind::Vector, false, 0, -kInf, kInf, Inherit::None};
  info.derived = true;
  return {info, nullptr, get};
}

// The same for one element of a joint.
template <class S, class P>
struct DerivedElementField {
  FieldInfo info;
  double (*get)(const S& s, const P& p, const ContactGeometry& g, std::size_t element);
};
template <class S, class P>
DerivedElementField<S, P> derived(std::string_view name, std::string_view unit, std::string_view doc,
                                  double (*get)(const S&, const P&, const ContactGeometry&, std::size_t)) {
  FieldInfo info{name, unit, doc, FieldKind::Real, false, 0, -kInf, kInf, Inherit::None};
  info.derived = true;
  return {info, get};
}

// Bytes the declarations cover; a model whose State has undeclared members fails the
// registration check, so nothing escapes checkpoints.
template <class S>
std::size_t declared_bytes(const std::vector<Field<S>>& fields) {
  std::size_t n = 0;
  for (const auto& f : fields)
    n += std::visit([](auto m) { return sizeof(typename member_type<decltype(m)>::type); }, f.member);
  return n;
}

}  // namespace talus
