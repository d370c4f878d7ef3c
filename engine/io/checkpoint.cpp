// Checkpoint writing and reading with the HDF5 C API. Every double is stored as a native
// IEEE double and read back without conversion, so restored values are bit-identical.
//
// Layout, format_version 10 (N balls, W walls, C contacts of a model; format 6 added
// domain_periodic, so a build that cannot run a periodic cell refuses its files; format 7
// dropped the fields that follow from the rest, fj_radius, pb_sigma and pb_tau, and
// keeps the dashpot force fd as the column dashpot; format 8 dropped the balls' columns
// load, mass and inertia, which follow from the contact forces and from radius and
// density (older files' are not read), and its k_tran and k_rot, whose least m/k is kept
// as the model attribute timestep_least_m_over_k (older files': computed from them);
// format 9 moved the flat joint's fj_kn and fj_ks into its property set, 0 where fj_emod
// gives them (older files' per-joint values: converted, flatjoint_stiffness_from_format_8);
// format 10 keeps a flat joint's fj_t1 as fj_t1_local, its components in the frame of the
// contact's normal, and derives fj_nbond (older files' fj_t1: converted, local_t1), and
// the rebuild reference as float offsets (older files': rounded); files before it restore
// to rounding, not bit for bit (also the contacts' gap, now single precision)):
//   /                 attrs format, format_version, talus_version (format 1: flat joints
//                     held a global fj_thetab and element shear forces: converted when
//                     read; formats 1 to 3 held flat-joint fields this one does not
//                     keep or derives: skipped, see retired())
//   /model            attrs: settings (gravity, timestep_*, skin, energy_tracking,
//                     reorder_every, domain_* with its periodic axes), state (time, step, dt, effective_skin, rebuild_count,
//                     forces_valid, rebuild_pending, next_wall_id, seed, energy_*;
//                     energy_bond_break is optional: older files lack it, read as 0)
//                     rebuild_origin; datasets rng (string), group_names (strings),
//                     rebuild_reference (R x 3 floats: offsets from rebuild_origin;
//                     before format 10 the positions, doubles), wall_travel (W)
//   /balls            attrs count, next_id; one dataset per column (N or N x 3),
//                     attribute_names (strings), attributes/<k> (N) for the k-th name
//   /walls            attr count; /walls/<k>: attrs id, name, velocity, spin, pivot, force,
//                     moment, disp, groups, one_sided; datasets vertices, facets, normal,
//                     attribute_names, attribute_values
//   /assignment       attr rule_count; groups default_0, default_1, rule_<k>: attrs name,
//                     type, g1, g2, model (name), gap; datasets value_fields (field names),
//                     value_data (K x 3)
//   /contacts         dataset models (names); /contacts/<model>: attr count, datasets of
//                     the common data, slip_changed (older files also hold e_strain,
//                     de_slip, de_dashpot, and before format 5 point: not read),
//                     dashpot (C x 3; only while a property set has dashpots: before
//                     format 7 the field fd), field_names, fields/<field> (C, or C x 3 for
//                     vectors; derived fields are not saved); models with
//                     elements (flat joints) add element_count (C), element_names and
//                     elements/<field>, flattened in contact order
//   /metadata         datasets keys, values (strings)
//   /histories        attr count; /histories/<k>: attrs name, probe ("" for a custom
//                     sampler), every; datasets steps (uint64), times, values (S each).
//                     Optional: files written before histories existed lack it.
//   /pressure_layers  attrs count, next_id; datasets group (uint64), point, axis (K x 3),
//                     stress, arc, height (K), lo_wall, hi_wall (uint32), id (int32).
//                     Optional: files written before membranes were kept lack it.
//   /cracks           attr count; datasets models (the contact-model names of the build
//                     that wrote it), time, step (uint64), pos (K x 3), normal (K x 3),
//                     size, mode (uint8), type (uint8), ball1 (uint64), piece2 (uint64),
//                     element (int32), model (uint8, index into models: mapped back by
//                     name, so a reordered registry restores the same models), energy
//                     (K each). Optional: files written before crack records lack it.
#include "io/checkpoint.hpp"

#include <hdf5.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <locale>
#include <map>
#include <sstream>
#include <type_traits>

#include "contact/flatjoint.hpp"
#include "core/error.hpp"
#include "core/model.hpp"
#include "io/atomic_file.hpp"
#include "io/hdf5_handle.hpp"
#include "measure/crack.hpp"
#include "measure/history.hpp"

namespace talus {

namespace {

constexpr const char* kFormatName = "talus checkpoint";

// ------------------------------------------------------------------ HDF5 plumbing

template <class T>
hid_t native_type() {
  if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
  else if constexpr (std::is_same_v<T, float>) return H5T_NATIVE_FLOAT;
  else if constexpr (std::is_same_v<T, std::uint64_t>) return H5T_NATIVE_UINT64;
  else if constexpr (std::is_same_v<T, std::int64_t>) return H5T_NATIVE_INT64;
  else if constexpr (std::is_same_v<T, std::uint32_t>) return H5T_NATIVE_UINT32;
  else if constexpr (std::is_same_v<T, std::int32_t>) return H5T_NATIVE_INT32;
  else if constexpr (std::is_same_v<T, std::uint16_t>) return H5T_NATIVE_UINT16;
  else if constexpr (std::is_same_v<T, std::uint8_t>) return H5T_NATIVE_UINT8;
  else static_assert(!sizeof(T), "no HDF5 type for this column type");
}

Hid vlen_string_type() {
  Hid t(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!t.valid() || H5Tset_size(t.get(), H5T_VARIABLE) < 0 ||
      H5Tset_cset(t.get(), H5T_CSET_UTF8) < 0)
    throw Error("cannot create the HDF5 string type");
  return t;
}

// ------------------------------------------------------------------ writing

class Writer {
 public:
  explicit Writer(hid_t file) : f_(file) {}
  static constexpr std::size_t kPart = std::size_t(1) << 16;  // rows a streamed column writes at once

  void group(const std::string& path) {
    Hid g(H5Gcreate2(f_, path.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!g.valid()) throw Error("cannot create group '" + path + "'");
  }

  // A dataset of rows x cols values (cols 0: one-dimensional).
  template <class T>
  void data(const std::string& path, const T* v, std::size_t rows, std::size_t cols = 0) {
    const auto [d, space] = create<T>(path, rows, cols);
    if (rows * (cols ? cols : 1) > 0 &&
        H5Dwrite(d.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0)
      throw Error("cannot write dataset '" + path + "'");
  }
  template <class T>
  void column(const std::string& path, const std::vector<T>& v) {
    data(path, v.data(), v.size());
  }
  void column(const std::string& path, const std::vector<Vec3>& v) {  // (Vec3: three packed doubles)
    data(path, v.empty() ? nullptr : v.data()->data(), v.size(), 3);
  }
  // A column of `rows` values of type T (a Vec3: three numbers a row), each from next(),
  // written a part at a time: saving a CF 3 core would otherwise hold a copy of every
  // contact column (some 1.4 kB a grain on top of the model).
  template <class T, class Next>
  void stream(const std::string& path, std::size_t rows, Next&& next) {
    constexpr bool vec = std::is_same_v<T, Vec3>;
    using Value = std::conditional_t<vec, double, T>;
    const std::size_t w = vec ? 3 : 1;
    const auto [d, space] = create<Value>(path, rows, vec ? 3 : 0);
    std::vector<Value> part(std::min(rows, kPart) * w);
    for (std::size_t first = 0; first < rows; first += kPart) {
      const std::size_t count = std::min(kPart, rows - first);
      for (std::size_t j = 0; j < count; ++j) {
        const T x = next();
        if constexpr (vec) part[3 * j] = x[0], part[3 * j + 1] = x[1], part[3 * j + 2] = x[2];
        else part[j] = x;
      }
      const hsize_t start[2] = {first, 0}, size[2] = {count, w};
      Hid mem(H5Screate_simple(vec ? 2 : 1, size, nullptr), H5Sclose);
      if (!mem.valid() || H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start, nullptr, size, nullptr) < 0 ||
          H5Dwrite(d.get(), native_type<Value>(), mem.get(), space.get(), H5P_DEFAULT, part.data()) < 0)
        throw Error("cannot write dataset '" + path + "'");
    }
  }
  // A column of one member of each record: column_of(path, cracks, [](const Crack& c) { return c.time; }).
  template <class Item, class Get>
  void column_of(const std::string& path, const std::vector<Item>& items, Get get) {
    using T = std::decay_t<decltype(get(items.front()))>;
    stream<T>(path, items.size(), [&, i = std::size_t(0)]() mutable { return get(items[i++]); });
  }

  void strings(const std::string& path, const std::vector<std::string>& v) {
    Hid t = vlen_string_type();
    const hsize_t n = v.size();
    Hid space(H5Screate_simple(1, &n, nullptr), H5Sclose);
    Hid d(H5Dcreate2(f_, path.c_str(), t.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT,
                     H5P_DEFAULT),
          H5Dclose);
    if (!space.valid() || !d.valid()) throw Error("cannot create dataset '" + path + "'");
    std::vector<const char*> p;
    for (const auto& s : v) p.push_back(s.c_str());
    if (n > 0 && H5Dwrite(d.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()) < 0)
      throw Error("cannot write dataset '" + path + "'");
  }

  template <class T>
  void attr(const std::string& obj, const std::string& name, const T& v) {
    if constexpr (std::is_same_v<T, Vec3>) {
      const double a[3] = {v[0], v[1], v[2]};
      attr_raw(obj, name, H5T_NATIVE_DOUBLE, 3, a);
    } else if constexpr (std::is_same_v<T, bool>) {
      const std::uint8_t b = v ? 1 : 0;
      attr_raw(obj, name, H5T_NATIVE_UINT8, 0, &b);
    } else {
      attr_raw(obj, name, native_type<T>(), 0, &v);
    }
  }
  void attr(const std::string& obj, const std::string& name, const std::string& v) {
    Hid t = vlen_string_type();
    const char* p = v.c_str();
    attr_raw(obj, name, t.get(), 0, &p);
  }
  void attr(const std::string& obj, const std::string& name, const char* v) {
    attr(obj, name, std::string(v));
  }

 private:
  // An empty dataset of rows x cols values of type T (cols 0: one-dimensional), and its space.
  template <class T>
  std::pair<Hid, Hid> create(const std::string& path, std::size_t rows, std::size_t cols) {
    const hsize_t dims[2] = {hsize_t(rows), hsize_t(cols)};
    Hid space(H5Screate_simple(cols ? 2 : 1, dims, nullptr), H5Sclose);
    Hid d(H5Dcreate2(f_, path.c_str(), native_type<T>(), space.get(), H5P_DEFAULT, H5P_DEFAULT,
                     H5P_DEFAULT),
          H5Dclose);
    if (!space.valid() || !d.valid()) throw Error("cannot create dataset '" + path + "'");
    return {std::move(d), std::move(space)};
  }
  void attr_raw(const std::string& obj, const std::string& name, hid_t type, hsize_t n,
                const void* v) {
    Hid space(n ? H5Screate_simple(1, &n, nullptr) : H5Screate(H5S_SCALAR), H5Sclose);
    Hid a(H5Acreate_by_name(f_, obj.c_str(), name.c_str(), type, space.get(), H5P_DEFAULT,
                            H5P_DEFAULT, H5P_DEFAULT),
          H5Aclose);
    if (!space.valid() || !a.valid() || H5Awrite(a.get(), type, v) < 0)
      throw Error("cannot write attribute '" + name + "' of '" + obj + "'");
  }
  hid_t f_;
};

// ------------------------------------------------------------------ reading

class Reader {
 public:
  explicit Reader(hid_t file) : f_(file) {}

  // Whether every component of the absolute `path` exists.
  bool exists(const std::string& path) const {
    std::size_t pos = 0;
    while ((pos = path.find('/', pos + 1)) != std::string::npos)
      if (H5Lexists(f_, path.substr(0, pos).c_str(), H5P_DEFAULT) <= 0) return false;
    return path == "/" || H5Lexists(f_, path.c_str(), H5P_DEFAULT) > 0;
  }
  bool has_attr(const std::string& obj, const std::string& name) const {
    return exists(obj) && H5Aexists_by_name(f_, obj.c_str(), name.c_str(), H5P_DEFAULT) > 0;
  }

  // A dataset of `cols` columns (0: one-dimensional); returns the row count. `rows`, when
  // not npos, is the required row count.
  template <class T>
  std::size_t data(const std::string& path, std::vector<T>& out, std::size_t cols = 0,
                   std::size_t rows = npos) const {
    Hid d = open(path);
    const std::size_t n = shape(path, d, cols, rows);
    out.resize(n * (cols ? cols : 1));
    if (!out.empty() &&
        H5Dread(d.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
      throw Error("cannot read dataset '" + path + "'");
    return n;
  }
  template <class T>
  std::vector<T> column(const std::string& path, std::size_t rows = npos) const {
    std::vector<T> v;
    data(path, v, 0, rows);
    return v;
  }
  // The row count of a dataset of `cols` columns (0: one-dimensional), checked for shape.
  std::size_t rows(const std::string& path, std::size_t cols) const { return shape(path, open(path), cols, npos); }
  // An N x 3 dataset as vectors, read straight into them (a Vec3 is three doubles).
  std::vector<Vec3> vectors(const std::string& path, std::size_t rows = npos) const {
    static_assert(sizeof(Vec3) == 3 * sizeof(double));
    Hid d = open(path);
    std::vector<Vec3> v(shape(path, d, 3, rows));
    if (!v.empty() && H5Dread(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
      throw Error("cannot read dataset '" + path + "'");
    return v;
  }
  // Components [first, first + count) of each row of an N x 3 dataset of doubles (part
  // of a vector column, without reading the rest).
  std::vector<double> components(const std::string& path, std::size_t rows, std::size_t first,
                                 std::size_t count) const {
    Hid d = open(path);
    shape(path, d, 3, rows);
    std::vector<double> out(rows * count);
    if (rows == 0) return out;
    Hid space(H5Dget_space(d.get()), H5Sclose);
    const hsize_t start[2] = {0, first}, size[2] = {rows, count};
    Hid mem(H5Screate_simple(2, size, nullptr), H5Sclose);
    if (!space.valid() || !mem.valid() ||
        H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start, nullptr, size, nullptr) < 0 ||
        H5Dread(d.get(), H5T_NATIVE_DOUBLE, mem.get(), space.get(), H5P_DEFAULT, out.data()) < 0)
      throw Error("cannot read dataset '" + path + "'");
    return out;
  }

  // Rows [first, first + count) of a dataset of `cols` columns (0: one-dimensional) as
  // doubles (integers converted by HDF5, exactly below 2^53): a long column read in parts.
  std::vector<double> row_range(const std::string& path, std::size_t cols, std::size_t first,
                                std::size_t count) const {
    Hid d = open(path);
    const std::size_t n = shape(path, d, cols, npos);
    if (first > n || count > n - first) throw Error("dataset '" + path + "' has too few rows");
    const std::size_t w = cols ? cols : 1;
    std::vector<double> out(count * w);
    if (count == 0) return out;
    Hid space(H5Dget_space(d.get()), H5Sclose);
    const hsize_t start[2] = {first, 0}, size[2] = {count, w};
    Hid mem(H5Screate_simple(cols ? 2 : 1, size, nullptr), H5Sclose);
    if (!space.valid() || !mem.valid() ||
        H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start, nullptr, size, nullptr) < 0 ||
        H5Dread(d.get(), H5T_NATIVE_DOUBLE, mem.get(), space.get(), H5P_DEFAULT, out.data()) < 0)
      throw Error("cannot read dataset '" + path + "'");
    return out;
  }

  std::vector<std::string> strings(const std::string& path, std::size_t rows = npos) const {
    Hid d = open(path);
    Hid space(H5Dget_space(d.get()), H5Sclose);
    Hid t = vlen_string_type();
    hsize_t n = 0;
    if (!space.valid() || H5Sget_simple_extent_ndims(space.get()) != 1 ||
        H5Sget_simple_extent_dims(space.get(), &n, nullptr) < 0)
      throw Error("dataset '" + path + "' is not a list of strings");
    if (rows != npos && n != rows)
      throw Error("dataset '" + path + "' has " + std::to_string(n) + " entries, expected " +
                  std::to_string(rows));
    std::vector<char*> p(n, nullptr);
    std::vector<std::string> out;
    if (n == 0) return out;
    if (H5Dread(d.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()) < 0)
      throw Error("cannot read dataset '" + path + "' as strings");
    for (char* s : p) out.emplace_back(s ? s : "");
    H5Dvlen_reclaim(t.get(), space.get(), H5P_DEFAULT, p.data());
    return out;
  }

  template <class T>
  T attr(const std::string& obj, const std::string& name) const {
    T v{};
    if constexpr (std::is_same_v<T, Vec3>) {
      double a[3];
      attr_raw(obj, name, H5T_NATIVE_DOUBLE, 3, a);
      v = Vec3(a[0], a[1], a[2]);
    } else if constexpr (std::is_same_v<T, bool>) {
      std::uint8_t b = 0;
      attr_raw(obj, name, H5T_NATIVE_UINT8, 0, &b);
      v = b != 0;
    } else if constexpr (std::is_same_v<T, std::string>) {
      Hid a = open_attr(obj, name);
      Hid t = vlen_string_type();
      Hid space(H5Aget_space(a.get()), H5Sclose);
      if (!space.valid() || H5Sget_simple_extent_type(space.get()) != H5S_SCALAR)
        throw Error("attribute '" + name + "' of '" + obj + "' is not a string");
      char* p = nullptr;
      if (H5Aread(a.get(), t.get(), &p) < 0)
        throw Error("cannot read attribute '" + name + "' of '" + obj + "' as a string");
      v = p ? p : "";
      H5Dvlen_reclaim(t.get(), space.get(), H5P_DEFAULT, &p);
    } else {
      attr_raw(obj, name, native_type<T>(), 0, &v);
    }
    return v;
  }

  static constexpr std::size_t npos = std::size_t(-1);

 private:
  Hid open(const std::string& path) const {
    if (!exists(path)) throw Error("missing dataset '" + path + "'");
    Hid d(H5Dopen2(f_, path.c_str(), H5P_DEFAULT), H5Dclose);
    if (!d.valid()) throw Error("cannot open dataset '" + path + "'");
    return d;
  }
  // The row count of dataset d, checked: `cols` columns (0: one-dimensional) and, when
  // `rows` is not npos, that many rows.
  static std::size_t shape(const std::string& path, const Hid& d, std::size_t cols, std::size_t rows) {
    Hid space(H5Dget_space(d.get()), H5Sclose);
    hsize_t dims[2] = {0, 0};
    const int rank = space.valid() ? H5Sget_simple_extent_ndims(space.get()) : -1;
    if (rank != (cols ? 2 : 1) || H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0 ||
        (cols && dims[1] != cols))
      throw Error("dataset '" + path + "' has the wrong shape (expected " +
                  (cols ? "N x " + std::to_string(cols) : std::string("N")) + ")");
    if (rows != npos && dims[0] != rows)
      throw Error("dataset '" + path + "' has " + std::to_string(dims[0]) +
                  " rows, expected " + std::to_string(rows));
    return std::size_t(dims[0]);
  }
  Hid open_attr(const std::string& obj, const std::string& name) const {
    if (!exists(obj)) throw Error("missing group '" + obj + "'");
    if (!has_attr(obj, name)) throw Error("missing attribute '" + name + "' of '" + obj + "'");
    Hid a(H5Aopen_by_name(f_, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!a.valid()) throw Error("cannot open attribute '" + name + "' of '" + obj + "'");
    return a;
  }
  void attr_raw(const std::string& obj, const std::string& name, hid_t type, hsize_t n,
                void* v) const {
    Hid a = open_attr(obj, name);
    Hid space(H5Aget_space(a.get()), H5Sclose);
    const hssize_t count = space.valid() ? H5Sget_simple_extent_npoints(space.get()) : -1;
    if (count != hssize_t(n ? n : 1))
      throw Error("attribute '" + name + "' of '" + obj + "' has " + std::to_string(count) +
                  " values, expected " + std::to_string(n ? n : 1));
    if (H5Aread(a.get(), type, v) < 0)
      throw Error("cannot read attribute '" + name + "' of '" + obj + "'");
  }
  hid_t f_;
};

// Names used as HDF5 link names must not contain '/' (and '.' alone means "here").
void require_link_name(const std::string& what, std::string_view name) {
  if (name.empty() || name == "." || name.find('/') != std::string_view::npos)
    throw Error(what + " '" + std::string(name) + "' cannot be stored in a checkpoint");
}

// The generator's state as text, independent of the global locale.
std::string rng_text(const std::mt19937_64& rng) {
  std::ostringstream os;
  os.imbue(std::locale::classic());
  os << rng;
  return os.str();
}

// A crack record the engine could have written: mode tension or shear, a known contact
// type, a model index below `models`, an element index >= -1. `what` names the record.
void check_crack(const Crack& c, std::size_t i, std::size_t models, const std::string& what) {
  const std::string item = what + " " + std::to_string(i);
  if (c.mode != Crack::Tension && c.mode != Crack::Shear)
    throw Error(item + ": invalid mode " + std::to_string(int(c.mode)) + " (1 tension, 2 shear)");
  if (int(c.type) >= kContactTypes)
    throw Error(item + ": invalid contact type " + std::to_string(int(c.type)));
  if (c.model >= models)
    throw Error(item + ": invalid model index " + std::to_string(int(c.model)) + " (" +
                std::to_string(models) + " models)");
  if (c.element < -1) throw Error(item + ": invalid element " + std::to_string(c.element));
}

// ------------------------------------------------------------------ save

void save_rule(Writer& w, const std::string& path, const ContactRule& r) {
  w.group(path);
  w.attr(path, "name", r.name);
  w.attr(path, "type", std::int32_t(r.type));
  w.attr(path, "g1", std::uint64_t(r.g1));
  w.attr(path, "g2", std::uint64_t(r.g2));
  w.attr(path, "model", std::string(contact_models().at(r.model).name));
  w.attr(path, "gap", r.gap);
  const auto& fields = contact_models()[r.model].fields;
  std::vector<std::string> names;
  std::vector<Vec3> values;
  for (const auto& pv : r.values) {
    names.emplace_back(fields.at(pv.field).name);
    values.push_back(pv.v);
  }
  w.strings(path + "/value_fields", names);
  w.column(path + "/value_data", values);
}

// A contact (or element) field's column of `rows` values from next(), stored as its
// kind says: vectors as three doubles, integers as int64, numbers as doubles.
template <class Next>
void write_field(Writer& w, const std::string& path, FieldKind kind, std::size_t rows, Next& next) {
  if (kind == FieldKind::Vector) w.stream<Vec3>(path, rows, next);
  else if (kind == FieldKind::Int) w.stream<std::int64_t>(path, rows, [&] { return std::int64_t(next()[0]); });
  else w.stream<double>(path, rows, [&] { return next()[0]; });
}

void save_all(hid_t file, const Model& m) {
  Writer w(file);

  w.attr("/", "format", kFormatName);
  w.attr("/", "format_version", std::int32_t(kCheckpointFormatVersion));
  w.attr("/", "talus_version", TALUS_VERSION);

  // ---- model settings and state
  const std::string M = "/model";
  w.group(M);
  w.attr(M, "gravity", m.gravity);
  w.attr(M, "timestep_kind", std::int32_t(m.timestep.kind));
  w.attr(M, "timestep_fixed", m.timestep.fixed);
  w.attr(M, "timestep_measure_steps", std::uint64_t(m.timestep.measure_steps));
  w.attr(M, "timestep_safety", m.timestep.safety);
  w.attr(M, "timestep_max", m.timestep.max);
  w.attr(M, "timestep_measured_dt", m.measured_dt());
  w.attr(M, "timestep_least_m_over_k", m.least_m_over_k());
  w.attr(M, "timestep_stiffness_valid", m.stiffness_valid());
  w.attr(M, "skin", m.skin);
  w.attr(M, "energy_tracking", m.energy_tracking);
  w.attr(M, "reorder_every", std::uint32_t(m.reorder_every));
  w.attr(M, "domain_active", m.domain.active);
  w.attr(M, "domain_lo", m.domain.lo);
  w.attr(M, "domain_hi", m.domain.hi);
  w.attr(M, "domain_condition", std::int32_t(m.domain.condition));
  w.attr(M, "domain_periodic", std::int32_t(m.domain.periodic[0] | m.domain.periodic[1] << 1 | m.domain.periodic[2] << 2));
  w.attr(M, "time", m.time());
  w.attr(M, "step", std::uint64_t(m.step()));
  w.attr(M, "dt", m.dt());
  w.attr(M, "effective_skin", m.effective_skin());
  w.attr(M, "rebuild_count", std::uint32_t(m.rebuild_count()));
  w.attr(M, "forces_valid", m.forces_valid());
  w.attr(M, "rebuild_pending", m.rebuild_pending());
  w.attr(M, "next_wall_id", std::uint32_t(m.next_wall_id()));
  w.attr(M, "seed", std::uint64_t(m.seed()));
  const Energy& e = m.energy();
  w.attr(M, "energy_body_work", e.body_work);
  w.attr(M, "energy_boundary_work", e.boundary_work);
  w.attr(M, "energy_local_damping", e.local_damping);
  w.attr(M, "energy_slip", e.slip);
  w.attr(M, "energy_dashpot", e.dashpot);
  w.attr(M, "energy_bond_break", e.bond_break);
  w.strings(M + "/rng", {rng_text(m.rng)});
  w.strings(M + "/group_names", m.group_names.names());
  {
    const RebuildReference& ref = m.rebuild_reference();
    w.attr(M, "rebuild_origin", ref.origin());
    w.data(M + "/rebuild_reference", ref.size() ? ref.offsets().data()->data() : nullptr, ref.size(), 3);
  }
  w.column(M + "/wall_travel", m.wall_travel());

  // ---- balls, every column in slot order
  const Balls& b = m.balls;
  const std::string B = "/balls";
  w.group(B);
  w.attr(B, "count", std::uint64_t(b.size()));
  w.attr(B, "next_id", std::uint64_t(b.next_id()));
  w.column(B + "/id", b.id);
  w.column(B + "/pos", b.pos);
  w.column(B + "/vel", b.vel);
  w.column(B + "/spin", b.spin);
  w.column(B + "/force", b.force);
  w.column(B + "/moment", b.moment);
  if (b.has_applied()) {
    w.column(B + "/applied_force", b.applied_force);
    w.column(B + "/applied_moment", b.applied_moment);
  } else {  // (absent columns are zeros: the format keeps one per ball)
    auto zero = [] { return Vec3(Vec3::Zero()); };
    w.stream<Vec3>(B + "/applied_force", b.size(), zero);
    w.stream<Vec3>(B + "/applied_moment", b.size(), zero);
  }
  w.column(B + "/disp", b.disp);
  w.column(B + "/radius", b.radius);
  w.column(B + "/density", b.density);
  w.column(B + "/damp", b.damp);
  w.column(B + "/fix", b.fix);
  w.column(B + "/flags", b.flags);
  w.column(B + "/groups", b.groups);
  w.column(B + "/clump", b.clump);
  std::vector<std::string> attr_names;
  for (const auto& [name, col] : b.attributes()) attr_names.push_back(name);
  w.strings(B + "/attribute_names", attr_names);
  w.group(B + "/attributes");
  {
    std::size_t k = 0;
    for (const auto& [name, col] : b.attributes())
      w.column(B + "/attributes/" + std::to_string(k++), col);
  }

  // ---- walls (by index in model.walls; names may hold any character)
  w.group("/walls");
  w.attr("/walls", "count", std::uint64_t(m.walls.size()));
  for (std::size_t k = 0; k < m.walls.size(); ++k) {
    const Wall& x = m.walls[k];
    const std::string W = "/walls/" + std::to_string(k);
    w.group(W);
    w.attr(W, "id", std::uint32_t(x.id));
    w.attr(W, "name", x.name);
    w.attr(W, "velocity", x.velocity);
    w.attr(W, "spin", x.spin);
    w.attr(W, "pivot", x.pivot);
    w.attr(W, "force", x.force);
    w.attr(W, "moment", x.moment);
    w.attr(W, "stiffness", x.stiffness);
    w.attr(W, "disp", x.disp);
    w.attr(W, "groups", std::uint64_t(x.groups));
    w.attr(W, "one_sided", x.one_sided);
    w.column(W + "/vertices", x.vertices);
    std::vector<std::uint32_t> fac(3 * x.facets.size());
    for (std::size_t f = 0; f < x.facets.size(); ++f)
      for (int c = 0; c < 3; ++c) fac[3 * f + c] = x.facets[f][c];
    w.data(W + "/facets", fac.data(), x.facets.size(), 3);
    // Normals are rotated incrementally as the wall spins; recomputing them from the
    // vertices would not give the same bits.
    w.column(W + "/normal", x.normal);
    std::vector<std::string> an;
    std::vector<double> av;
    for (const auto& [name, v] : x.attributes) an.push_back(name), av.push_back(v);
    w.strings(W + "/attribute_names", an);
    w.column(W + "/attribute_values", av);
  }

  // ---- assignment
  const std::string A = "/assignment";
  w.group(A);
  w.attr(A, "rule_count", std::uint64_t(m.assignment.rules().size()));
  for (int t = 0; t < kContactTypes; ++t)
    save_rule(w, A + "/default_" + std::to_string(t), m.assignment.default_rule(ContactType(t)));
  for (std::size_t k = 0; k < m.assignment.rules().size(); ++k)
    save_rule(w, A + "/rule_" + std::to_string(k), m.assignment.rules()[k]);

  // ---- contacts, per model by name
  w.group("/contacts");
  std::vector<std::string> models;
  for (std::size_t g = 0; g < m.model_count(); ++g) {
    const ContactGroupBase& G = m.group(std::uint8_t(g));
    const std::string name(G.name());
    require_link_name("contact model", name);
    models.push_back(name);
    const std::string C = "/contacts/" + name;
    const std::size_t n = G.size();
    w.group(C);
    w.attr(C, "count", std::uint64_t(n));
    // (each column streamed from the contacts: no copy of them)
    auto common = [&](const char* column, auto get) {
      using T = std::decay_t<decltype(get(G.common[0]))>;
      w.stream<T>(C + "/" + column, n, [&, i = std::size_t(0)]() mutable { return get(G.common[i++]); });
    };
    common("id1", [](const ContactCommon& c) { return std::uint64_t(c.id1); });
    common("piece2", [](const ContactCommon& c) { return c.piece2; });
    common("type", [](const ContactCommon& c) { return std::uint8_t(c.type); });
    common("rule", [](const ContactCommon& c) { return c.rule; });
    common("pair", [](const ContactCommon& c) { return c.pair; });
    common("fresh", [](const ContactCommon& c) { return std::uint8_t(c.fresh ? 1 : 0); });
    common("normal", [](const ContactCommon& c) { return c.normal; });
    common("gap", [](const ContactCommon& c) { return double(c.gap); });
    common("force", [](const ContactCommon& c) { return c.force; });
    common("moment", [](const ContactCommon& c) { return c.moment; });
    // What the last force computation reported for events (its energy increments are
    // already in the model's totals).
    common("slip_changed", [](const ContactCommon& c) { return std::uint8_t(c.slip_changed ? 1 : 0); });
    if (!G.dashpot.empty()) w.column(C + "/dashpot", G.dashpot);
    const auto& fields = G.fields();
    std::vector<std::string> fnames;
    w.group(C + "/fields");
    for (std::size_t k = 0; k < fields.size(); ++k) {
      const FieldInfo& f = fields[k];
      if (f.derived) continue;  // (follows from what is saved)
      require_link_name("contact field", f.name);
      fnames.emplace_back(f.name);
      auto value = [&, i = std::uint32_t(0)]() mutable { return G.get(i++, k); };
      write_field(w, C + "/fields/" + std::string(f.name), f.kind, n, value);
    }
    w.strings(C + "/field_names", fnames);
    // Elements (flat joints): a count per contact, then each element field flattened in
    // contact order.
    const auto& efields = G.element_fields();
    if (!efields.empty()) {
      auto count = [&](std::uint32_t i) { return std::uint64_t(G.element_count(i)); };
      std::size_t total = 0;
      for (std::uint32_t i = 0; i < n; ++i) total += count(i);
      w.stream<std::uint64_t>(C + "/element_count", n, [&, i = std::uint32_t(0)]() mutable { return count(i++); });
      w.group(C + "/elements");
      std::vector<std::string> enames;
      for (std::size_t k = 0; k < efields.size(); ++k) {
        const FieldInfo& f = efields[k];
        if (f.derived) continue;  // (follows from what is saved)
        require_link_name("element field", f.name);
        enames.emplace_back(f.name);
        // in contact order, element by element
        auto value = [&, i = std::uint32_t(0), e = std::size_t(0)]() mutable {
          while (e == count(i)) ++i, e = 0;
          return G.get_element(i, e++, k);
        };
        write_field(w, C + "/elements/" + std::string(f.name), f.kind, total, value);
      }
      w.strings(C + "/element_names", enames);
    }
  }
  w.strings("/contacts/models", models);

  // ---- metadata (e.g. the parameters a sample was generated with)
  {
    std::vector<std::string> keys, values;
    for (const auto& [k, v] : m.metadata) keys.push_back(k), values.push_back(v);
    w.group("/metadata");
    w.strings("/metadata/keys", keys);
    w.strings("/metadata/values", values);
  }

  // ---- histories, in order (names may hold any character)
  const auto& hs = m.histories.all();
  w.group("/histories");
  w.attr("/histories", "count", std::uint64_t(hs.size()));
  for (std::size_t k = 0; k < hs.size(); ++k) {
    const History& h = hs[k];
    const std::string H = "/histories/" + std::to_string(k);
    w.group(H);
    w.attr(H, "name", h.name);
    w.attr(H, "probe", h.probe);
    w.attr(H, "every", std::uint64_t(h.every));
    w.column(H + "/steps", h.steps);
    w.column(H + "/times", h.times);
    w.column(H + "/values", h.values);
  }

  // ---- clumps, by index; pebbles and body-frame centres flattened in clump order
  {
    const std::string C = "/clumps";
    const auto& cs = m.clumps;
    std::vector<BallId> pebbles;
    std::vector<Vec3> body;
    for (const Clump& c : cs) {
      pebbles.insert(pebbles.end(), c.pebbles.begin(), c.pebbles.end());
      body.insert(body.end(), c.body.begin(), c.body.end());
    }
    w.group(C);
    w.attr(C, "count", std::uint64_t(cs.size()));
    w.column_of(C + "/pebble_count", cs, [](const Clump& c) { return std::uint64_t(c.pebbles.size()); });
    w.column(C + "/pebbles", pebbles);
    w.column(C + "/body", body);
    w.column_of(C + "/mass", cs, [](const Clump& c) { return c.mass; });
    w.column_of(C + "/inertia", cs, [](const Clump& c) { return c.inertia; });
    w.column_of(C + "/orientation_w", cs, [](const Clump& c) { return c.q.w(); });
    w.column_of(C + "/orientation_xyz", cs, [](const Clump& c) { return Vec3(c.q.vec()); });
    w.column_of(C + "/pos", cs, [](const Clump& c) { return c.pos; });
    w.column_of(C + "/vel", cs, [](const Clump& c) { return c.vel; });
    w.column_of(C + "/angular_momentum", cs, [](const Clump& c) { return c.L; });
    w.column_of(C + "/damp", cs, [](const Clump& c) { return c.damp; });
  }

  // ---- pressure layers (membranes), in order
  {
    const std::string P = "/pressure_layers";
    const auto& ps = m.pressure_layers();
    w.group(P);
    w.attr(P, "count", std::uint64_t(ps.size()));
    w.attr(P, "next_id", std::int64_t(m.next_pressure_layer_id()));
    w.column_of(P + "/group", ps, [](const PressureLayer& p) { return p.group; });
    w.column_of(P + "/point", ps, [](const PressureLayer& p) { return p.point; });
    w.column_of(P + "/axis", ps, [](const PressureLayer& p) { return p.axis; });
    w.column_of(P + "/stress", ps, [](const PressureLayer& p) { return p.stress; });
    w.column_of(P + "/arc", ps, [](const PressureLayer& p) { return p.arc; });
    w.column_of(P + "/height", ps, [](const PressureLayer& p) { return p.height; });
    w.column_of(P + "/lo_wall", ps, [](const PressureLayer& p) { return p.lo_wall; });
    w.column_of(P + "/hi_wall", ps, [](const PressureLayer& p) { return p.hi_wall; });
    w.column_of(P + "/id", ps, [](const PressureLayer& p) { return std::int32_t(p.id); });
  }

  // ---- crack records, in order; models by name (an index into this build's names)
  const std::string K = "/cracks";
  const auto& ks = m.cracks;
  const std::size_t nk = ks.size();
  std::vector<std::string> knames;
  for (const auto& e : contact_models()) knames.emplace_back(e.name);
  for (std::size_t i = 0; i < nk; ++i) check_crack(ks[i], i, knames.size(), "crack record");
  w.group(K);
  w.attr(K, "count", std::uint64_t(nk));
  w.strings(K + "/models", knames);
  w.column_of(K + "/time", ks, [](const Crack& c) { return c.time; });
  w.column_of(K + "/step", ks, [](const Crack& c) { return c.step; });
  w.column_of(K + "/pos", ks, [](const Crack& c) { return c.pos; });
  w.column_of(K + "/normal", ks, [](const Crack& c) { return c.normal; });
  w.column_of(K + "/size", ks, [](const Crack& c) { return c.size; });
  w.column_of(K + "/mode", ks, [](const Crack& c) { return c.mode; });
  w.column_of(K + "/type", ks, [](const Crack& c) { return std::uint8_t(c.type); });
  w.column_of(K + "/ball1", ks, [](const Crack& c) { return c.ball1; });
  w.column_of(K + "/piece2", ks, [](const Crack& c) { return c.piece2; });
  w.column_of(K + "/element", ks, [](const Crack& c) { return c.element; });
  w.column_of(K + "/model", ks, [](const Crack& c) { return c.model; });
  w.column_of(K + "/energy", ks, [](const Crack& c) { return c.energy; });
}

// ------------------------------------------------------------------ restore

// Everything a checkpoint holds, read and checked before the model is touched.
struct Saved {
  Vec3 gravity;
  TimestepMode timestep;
  double measured_dt = kInf, least_m_over_k = kInf, skin = 0;
  bool stiffness_valid = false;  // least_m_over_k is from the forces' last gather
  bool energy_tracking = false;
  std::uint32_t reorder_every = 0;
  Domain domain;
  double time = 0, dt = 0, effective_skin = 0;
  std::uint64_t step = 0, seed = 0;
  std::uint32_t rebuild_count = 0;
  bool forces_valid = false, rebuild_pending = true;
  WallId next_wall_id = 1;
  Energy energy;
  std::mt19937_64 rng;
  std::vector<std::string> group_names;
  RebuildReference rebuild_reference;
  int version = 0;  // of the file's format
  std::vector<double> wall_travel;

  struct BallData {
    BallId next_id = 1;
    std::vector<BallId> id;
    std::vector<Vec3> pos, vel, spin, force, moment, applied_force, applied_moment, disp;
    std::vector<double> radius, density, damp;
    std::vector<std::uint8_t> fix, flags;
    std::vector<GroupMask> groups;
    std::vector<std::int32_t> clump;
    std::vector<double> k_tran, k_rot;  // files before format 8: the timestep stiffness sums
    std::vector<std::pair<std::string, std::vector<double>>> attributes;
  } balls;

  struct WallData {
    WallId id = 0;
    std::string name;
    std::vector<Vec3> vertices, normal;
    std::vector<std::array<std::uint32_t, 3>> facets;
    Vec3 velocity, spin, pivot, force, moment, disp;
    double stiffness = 0;
    GroupMask groups = 0;
    bool one_sided = false;
    std::map<std::string, double> attributes;
  };
  std::vector<WallData> walls;

  ContactRule defaults[kContactTypes];
  std::vector<ContactRule> rules;

  // A field's values: one number per contact (or element), three for a vector field.
  // Compact because it is read while the contacts are already made (the restore's
  // memory peak): a vector column whose third components are all +0 (the in-plane fields:
  // a flat joint's element shear forces and bend rotation) keeps two numbers a value,
  // and a column whose values are all the same (the shared properties of a uniform
  // sample, held together) can be compressed to one.
  struct Column {
    bool vector = false;
    bool planar = false;  // (a vector column without its zero third components)
    std::size_t n = 0;    // values
    std::vector<double> v;
    std::size_t width() const { return vector ? (planar ? 2 : 3) : 1; }
    bool constant() const { return n > 1 && v.size() == width(); }
    Vec3 at(std::size_t i) const {
      if (constant()) i = 0;
      const std::size_t w = width();
      return vector ? Vec3(v[w * i], v[w * i + 1], planar ? 0.0 : v[w * i + 2]) : Vec3(v[i], 0, 0);
    }
    void put(std::size_t i, const Vec3& x) {  // (on a column not compressed yet)
      if (vector) v[3 * i] = x.x(), v[3 * i + 1] = x.y(), v[3 * i + 2] = x.z();
      else v[i] = x.x();
    }
    void compress() {  // bit for bit: to one value when all are the same
      const std::size_t w = width();
      if (n < 2) return;
      bool same = true;
      for (std::size_t j = w; j < v.size() && same; ++j) same = std::memcmp(&v[j], &v[j % w], sizeof(double)) == 0;
      if (!same) return;
      v.resize(w);
      v.shrink_to_fit();
    }
  };
  // A model's contacts, read into a group of their own (the model takes it over when
  // everything has been read): each column is written into the contacts as soon as it
  // is read and then freed, so the restore's peak is the contacts and one column.
  struct ContactData {
    std::uint8_t model = 0;
    std::unique_ptr<ContactGroupBase> group;
  };
  std::vector<ContactData> contacts;

  std::vector<History> histories;  // samplers empty (rebuilt when applied)
  std::map<std::string, std::string> metadata;
  std::vector<Crack> cracks;       // models mapped to this build's indices
  std::vector<Clump> clumps;
  std::vector<PressureLayer> pressure_layers;
  int next_pressure_layer_id = 1;
};

std::uint8_t find_model(const std::string& name, const std::string& item) {
  try {
    return model_index(name);
  } catch (const Error& e) {
    throw Error(item + ": " + e.what());
  }
}

std::size_t find_field(std::uint8_t model, const std::string& name, const std::string& item) {
  return field_index(contact_models()[model].fields, name, "field",
                     item + " (contact model '" + std::string(contact_models()[model].name) + "')");
}

ContactRule read_rule(const Reader& r, const std::string& path) {
  if (!r.exists(path)) throw Error("missing group '" + path + "'");
  ContactRule x;
  x.name = r.attr<std::string>(path, "name");
  x.type = r.attr<std::int32_t>(path, "type");
  if (x.type < -1 || x.type >= kContactTypes)
    throw Error("rule '" + path + "': invalid contact type " + std::to_string(x.type));
  x.g1 = r.attr<std::uint64_t>(path, "g1");
  x.g2 = r.attr<std::uint64_t>(path, "g2");
  x.model = find_model(r.attr<std::string>(path, "model"), "rule '" + path + "'");
  x.gap = r.attr<double>(path, "gap");
  const auto names = r.strings(path + "/value_fields");
  const auto values = r.vectors(path + "/value_data", names.size());
  for (std::size_t k = 0; k < names.size(); ++k)
    x.values.push_back(
        {std::uint16_t(find_field(x.model, names[k], "rule '" + path + "'")), values[k]});
  // A flat-joint rule of a file before format 9 may give fj_kn or fj_ks beside fj_emod,
  // which replaced them then: dropped, as they were (such a rule is refused now).
  if (contact_models()[x.model].name == "flatjoint") {
    const auto& fs = contact_models()[x.model].fields;
    const auto named = [&](const PropValue& pv, std::string_view n) { return fs[pv.field].name == n; };
    const bool modulus = std::any_of(x.values.begin(), x.values.end(),
                                     [&](const PropValue& pv) { return named(pv, "fj_emod") && pv.v.x() > 0; });
    if (modulus)
      std::erase_if(x.values, [&](const PropValue& pv) { return named(pv, "fj_kn") || named(pv, "fj_ks"); });
  }
  return x;
}

// Fields (and element fields) that older builds saved and this one no longer keeps,
// because they repeat or follow from what is kept: skipped when read. Flat joints until
// 2026-12-15: fj_force and fj_moment (the contact's force and moment) and each element's
// bending moment mb. (Element fields a build derives, such as a flat-joint element's fn
// and gap, saved up to format 3, are known by name and skipped as derived.)
bool retired(std::string_view model, std::string_view field) {
  return model == "flatjoint" && (field == "fj_force" || field == "fj_moment" || field == "mb");
}

// Whether the n doubles at v are all +0, bit for bit (so that a -0 is never taken for an
// absent value).
bool all_plus_zero(const double* v, std::size_t n) {
  const double zero = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (std::memcmp(&v[i], &zero, sizeof zero) != 0) return false;
  return true;
}
bool all_plus_zero(const std::vector<Vec3>& v) {
  return all_plus_zero(v.empty() ? nullptr : v.data()->data(), 3 * v.size());
}

// A field's column of n values (n x 3 for a vector field). A vector column's third
// components are read first: when all are +0 only the first two are read (planar),
// unless `planar` is false (a column that is converted value by value).
Saved::Column read_column(const Reader& r, const std::string& path, FieldKind kind, std::size_t n,
                          bool planar = true) {
  Saved::Column c;
  c.n = n;
  if (kind == FieldKind::Vector) {
    c.vector = true;
    if (planar) {
      const std::vector<double> z = r.components(path, n, 2, 1);
      c.planar = all_plus_zero(z.data(), z.size());
    }
    if (c.planar) c.v = r.components(path, n, 0, 2);
    else r.data(path, c.v, 3, n);
  } else {  // (an integer column converted by HDF5 as it reads: no second copy)
    c.v = r.column<double>(path, n);
  }
  return c;
}

// Columns of fields (field index, values) or of element fields (flattened in contact order).
using Columns = std::vector<std::pair<std::size_t, Saved::Column>>;

// Format 1 stored a flat joint's bend rotation and its elements' shear forces as global
// vectors, and each element's bending moment mb (now not kept: it follows from the
// interface's gap and rotation). Format 2 stores the rotation and the shear forces in
// the interface frame: along fj_t1 and along n x fj_t1.
void flatjoint_from_format_1(const ContactGroupBase& G, const Saved::Column& t1, Columns& fields, Columns& elements) {
  const auto& finfo = G.fields();
  const auto& efields = G.element_fields();
  const std::vector<ContactCommon>& common = G.common;
  auto in_frame = [&](Saved::Column& v, std::size_t j, std::size_t i) {
    const Vec3 a = t1.at(i), b = common[i].normal.cross(a), x = v.at(j);
    v.put(j, Vec3(x.dot(a), x.dot(b), 0));
  };
  for (auto& [k, v] : fields)
    if (finfo[k].name == "fj_thetab")
      for (std::size_t i = 0; i < common.size(); ++i) in_frame(v, i, i);
  for (auto& [k, v] : elements) {
    if (efields[k].name != "fs") continue;
    std::size_t j = 0;
    for (std::size_t i = 0; i < common.size(); ++i)
      for (std::size_t e = 0; e < G.element_count(std::uint32_t(i)); ++e) in_frame(v, j++, i);
  }
}

// Files before format 9 kept a flat joint's stiffnesses per area in the joint, computed
// from fj_emod and the radii when it was made, or set by hand; now its set keeps them,
// and with fj_emod > 0 they follow from the current radii. A joint whose saved values
// are what its modulus gives has them dropped (0); one whose values differ (set by hand,
// or the radii changed since) keeps them and loses its modulus (fj_emod 0). Either way
// it restores with the stiffnesses it had, bit for bit.
void flatjoint_stiffness_from_format_8(const ContactGroupBase& G, Columns& fields, const Saved::BallData& balls) {
  const auto& finfo = G.fields();
  Saved::Column *emod = nullptr, *kratio = nullptr, *kn = nullptr, *ks = nullptr;
  for (auto& [k, v] : fields) {
    const std::string_view n = finfo[k].name;
    if (n == "fj_emod") emod = &v;
    if (n == "fj_kratio") kratio = &v;
    if (n == "fj_kn") kn = &v;
    if (n == "fj_ks") ks = &v;
  }
  if (!emod || !kratio || !kn || !ks) return;
  std::vector<std::pair<BallId, double>> radius(balls.id.size());
  for (std::size_t i = 0; i < radius.size(); ++i) radius[i] = {balls.id[i], balls.radius[i]};
  std::sort(radius.begin(), radius.end());
  auto radius_of = [&](std::uint64_t id) {
    const auto it = std::lower_bound(radius.begin(), radius.end(), std::pair<BallId, double>(BallId(id), -kInf));
    if (it == radius.end() || it->first != id) throw Error("flat joint of ball " + std::to_string(id) + ": no such ball");
    return it->second;
  };
  // (the columns may have been compressed to one value: one per joint while converted)
  for (Saved::Column* c : {emod, kn, ks}) {
    std::vector<double> v(c->n);
    for (std::size_t i = 0; i < c->n; ++i) v[i] = c->at(i).x();
    c->v = std::move(v);
  }
  const std::vector<ContactCommon>& common = G.common;
  for (std::size_t i = 0; i < common.size(); ++i) {
    if (emod->v[i] <= 0) continue;
    const ContactCommon& c = common[i];
    FlatJointShared p;
    p.fj_emod = emod->v[i], p.fj_kratio = kratio->at(i).x();
    const bool facet = c.type == ContactType::BallFacet;
    const auto k = FlatJointModel::stiffness(p, c.type, radius_of(c.id1), facet ? 0.0 : radius_of(c.piece2));
    if (k.kn == kn->v[i] && k.ks == ks->v[i]) kn->v[i] = ks->v[i] = 0;
    else emod->v[i] = 0;
  }
  emod->compress(), kn->compress(), ks->compress();
}

// Writes columns of fields into every contact of G, all of a contact's at once (shared
// property sets: one new set a contact, not one per field).
void write_fields(ContactGroupBase& G, const Columns& columns) {
  std::vector<PropValue> row(columns.size());
  for (std::size_t i = 0; i < G.size(); ++i) {
    for (std::size_t j = 0; j < row.size(); ++j) row[j] = {std::uint16_t(columns[j].first), columns[j].second.at(i)};
    G.set_fields(std::uint32_t(i), row);
  }
}

// Writes element field k into G's elements, each value from next(), in contact order (a
// flattened column read whole, or one read in parts: ColumnParts).
template <class Next>
void write_elements(ContactGroupBase& G, std::size_t k, Next&& next) {
  for (std::size_t i = 0; i < G.size(); ++i)
    for (std::size_t e = 0; e < G.element_count(std::uint32_t(i)); ++e) G.set_element(std::uint32_t(i), e, k, next());
}

// A column read a part at a time, row by row: a whole column of a CF 3 core (1.4 million
// joints, 4.2 million elements) would add 11-100 MB to the restore's peak.
class ColumnParts {
 public:
  ColumnParts(const Reader& r, std::string path, FieldKind kind, std::size_t rows)
      : r_(r), path_(std::move(path)), w_(kind == FieldKind::Vector ? 3 : 1), rows_(rows) {
    const std::size_t n = r_.rows(path_, w_ == 3 ? 3 : 0);
    if (n != rows_)
      throw Error("dataset '" + path_ + "' has " + std::to_string(n) + " rows, expected " + std::to_string(rows_));
  }
  Vec3 next() {
    if (j_ == first_ + part_.size() / w_) {
      first_ = j_;
      part_ = r_.row_range(path_, w_ == 3 ? 3 : 0, first_, std::min(kPart, rows_ - first_));
    }
    const double* v = &part_[(j_++ - first_) * w_];
    return w_ == 3 ? Vec3(v[0], v[1], v[2]) : Vec3(v[0], 0, 0);
  }

 private:
  static constexpr std::size_t kPart = std::size_t(1) << 16;
  const Reader& r_;
  std::string path_;
  std::size_t w_, rows_, j_ = 0, first_ = 0;  // row j_ next; the part holds rows [first_, ...)
  std::vector<double> part_;
};

void stream_field(ContactGroupBase& G, std::size_t k, ColumnParts column) {
  for (std::size_t i = 0; i < G.size(); ++i) G.set(std::uint32_t(i), k, column.next());
}

// Files before format 10 kept a flat joint's fj_t1 as a vector; now its two components
// in the frame of the contact's normal, fj_t1_local (FlatJointState): converted to
// rounding (a joint's t1 moves by about 1e-16 rad).
Vec3 local_t1(const Vec3& t1, const ContactCommon& c) {
  const InPlane l = FlatJointModel::local_t1(t1, c.normal);
  return Vec3(l[0], l[1], 0);
}


Saved read_all(const Reader& r) {
  Saved s;
  const int version = s.version = r.attr<std::int32_t>("/", "format_version");
  if (version > kCheckpointFormatVersion || version < 1)
    throw Error("checkpoint format version " + std::to_string(version) +
                " is not supported (this build reads version " +
                std::to_string(kCheckpointFormatVersion) + ")");

  const std::string M = "/model";
  s.gravity = r.attr<Vec3>(M, "gravity");
  const std::int32_t kind = r.attr<std::int32_t>(M, "timestep_kind");
  if (kind < TimestepMode::Auto || kind > TimestepMode::Measure)
    throw Error("attribute 'timestep_kind' of '/model': invalid value " + std::to_string(kind));
  s.timestep.kind = TimestepMode::Kind(kind);
  s.timestep.fixed = r.attr<double>(M, "timestep_fixed");
  s.timestep.measure_steps = r.attr<std::uint64_t>(M, "timestep_measure_steps");
  s.timestep.safety = r.attr<double>(M, "timestep_safety");
  s.timestep.max = r.attr<double>(M, "timestep_max");
  s.measured_dt = r.attr<double>(M, "timestep_measured_dt");
  if (r.has_attr(M, "timestep_least_m_over_k")) {
    s.least_m_over_k = r.attr<double>(M, "timestep_least_m_over_k");
    s.stiffness_valid = r.attr<bool>(M, "timestep_stiffness_valid");
  }
  s.skin = r.attr<double>(M, "skin");
  s.energy_tracking = r.attr<bool>(M, "energy_tracking");
  s.reorder_every = r.attr<std::uint32_t>(M, "reorder_every");
  if (r.has_attr(M, "domain_active")) {  // older checkpoints have no domain
    s.domain.active = r.attr<bool>(M, "domain_active");
    s.domain.lo = r.attr<Vec3>(M, "domain_lo");
    s.domain.hi = r.attr<Vec3>(M, "domain_hi");
    const std::int32_t c = r.attr<std::int32_t>(M, "domain_condition");
    if (c != Domain::Destroy && c != Domain::Stop)
      throw Error("attribute 'domain_condition' of '/model': invalid value " + std::to_string(c));
    s.domain.condition = Domain::Condition(c);
    if (r.has_attr(M, "domain_periodic")) {  // bits x, y, z; older checkpoints have none
      const std::int32_t p = r.attr<std::int32_t>(M, "domain_periodic");
      if (p < 0 || p > 7) throw Error("attribute 'domain_periodic' of '/model': invalid value " + std::to_string(p));
      for (int k = 0; k < 3; ++k) s.domain.periodic[k] = (p >> k) & 1;
    }
  }
  s.time = r.attr<double>(M, "time");
  s.step = r.attr<std::uint64_t>(M, "step");
  s.dt = r.attr<double>(M, "dt");
  s.effective_skin = r.attr<double>(M, "effective_skin");
  s.rebuild_count = r.attr<std::uint32_t>(M, "rebuild_count");
  s.forces_valid = r.attr<bool>(M, "forces_valid");
  s.rebuild_pending = r.attr<bool>(M, "rebuild_pending");
  s.next_wall_id = r.attr<std::uint32_t>(M, "next_wall_id");
  s.seed = r.attr<std::uint64_t>(M, "seed");
  s.energy.body_work = r.attr<double>(M, "energy_body_work");
  s.energy.boundary_work = r.attr<double>(M, "energy_boundary_work");
  s.energy.local_damping = r.attr<double>(M, "energy_local_damping");
  s.energy.slip = r.attr<double>(M, "energy_slip");
  s.energy.dashpot = r.attr<double>(M, "energy_dashpot");
  if (r.has_attr(M, "energy_bond_break"))  // older checkpoints have no bond breaks
    s.energy.bond_break = r.attr<double>(M, "energy_bond_break");
  {
    std::istringstream is(r.strings(M + "/rng", 1)[0]);
    is.imbue(std::locale::classic());
    is >> s.rng;
    if (is.fail()) throw Error("dataset '/model/rng': not a random-number generator state");
  }
  s.group_names = r.strings(M + "/group_names");
  if (r.exists("/metadata")) {  // absent from files written before it existed
    const auto keys = r.strings("/metadata/keys");
    const auto values = r.strings("/metadata/values", keys.size());
    for (std::size_t k = 0; k < keys.size(); ++k) s.metadata[keys[k]] = values[k];
  }
  if (s.group_names.size() > std::size_t(GroupNames::kMax))
    throw Error("dataset '/model/group_names': more than 64 groups");
  {
    // (float offsets from an origin, read as doubles: exact; before format 10 the
    // positions themselves, rounded as a rebuild now keeps them)
    const std::vector<Vec3> ref = r.vectors(M + "/rebuild_reference");
    if (version >= 10) {
      std::vector<RebuildReference::Offset> offsets(ref.size());
      for (std::size_t i = 0; i < ref.size(); ++i) offsets[i] = ref[i].cast<float>();
      s.rebuild_reference.assign(r.attr<Vec3>(M, "rebuild_origin"), std::move(offsets));
    } else {
      s.rebuild_reference.set(ref);
    }
  }

  // ---- balls
  const std::string B = "/balls";
  auto& b = s.balls;
  const std::size_t n = r.attr<std::uint64_t>(B, "count");
  b.next_id = r.attr<std::uint64_t>(B, "next_id");
  b.id = r.column<BallId>(B + "/id", n);
  b.pos = r.vectors(B + "/pos", n);
  b.vel = r.vectors(B + "/vel", n);
  b.spin = r.vectors(B + "/spin", n);
  b.force = r.vectors(B + "/force", n);
  b.moment = r.vectors(B + "/moment", n);
  b.applied_force = r.vectors(B + "/applied_force", n);
  b.applied_moment = r.vectors(B + "/applied_moment", n);
  b.disp = r.vectors(B + "/disp", n);
  b.radius = r.column<double>(B + "/radius", n);
  b.density = r.column<double>(B + "/density", n);
  b.damp = r.column<double>(B + "/damp", n);
  b.fix = r.column<std::uint8_t>(B + "/fix", n);
  b.flags = r.column<std::uint8_t>(B + "/flags", n);
  b.groups = r.column<GroupMask>(B + "/groups", n);
  b.clump = r.column<std::int32_t>(B + "/clump", n);
  if (r.exists(B + "/k_tran")) {  // before format 8: per-ball sums, whose least m/k apply() takes
    b.k_tran = r.column<double>(B + "/k_tran", n);
    b.k_rot = r.column<double>(B + "/k_rot", n);
  }
  const auto attr_names = r.strings(B + "/attribute_names");
  for (std::size_t k = 0; k < attr_names.size(); ++k) {
    if (attr_names[k].empty()) throw Error("dataset '/balls/attribute_names': an empty name");
    b.attributes.emplace_back(attr_names[k],
                              r.column<double>(B + "/attributes/" + std::to_string(k), n));
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (b.id[i] == 0 || b.id[i] >= b.next_id)
      throw Error("dataset '/balls/id': invalid ball id " + std::to_string(b.id[i]) +
                  " (next id " + std::to_string(b.next_id) + ")");
  }

  // ---- walls
  const std::size_t nw = r.attr<std::uint64_t>("/walls", "count");
  for (std::size_t k = 0; k < nw; ++k) {
    const std::string W = "/walls/" + std::to_string(k);
    Saved::WallData x;
    x.id = r.attr<std::uint32_t>(W, "id");
    if (x.id == 0 || x.id >= s.next_wall_id)
      throw Error("wall '" + W + "': invalid id " + std::to_string(x.id));
    for (const auto& o : s.walls)
      if (o.id == x.id) throw Error("wall '" + W + "': id " + std::to_string(x.id) + " used twice");
    x.name = r.attr<std::string>(W, "name");
    x.velocity = r.attr<Vec3>(W, "velocity");
    x.spin = r.attr<Vec3>(W, "spin");
    x.pivot = r.attr<Vec3>(W, "pivot");
    x.force = r.attr<Vec3>(W, "force");
    x.moment = r.attr<Vec3>(W, "moment");
    if (r.has_attr(W, "stiffness")) x.stiffness = r.attr<double>(W, "stiffness");  // older files: 0
    x.disp = r.attr<Vec3>(W, "disp");
    x.groups = r.attr<std::uint64_t>(W, "groups");
    x.one_sided = r.attr<bool>(W, "one_sided");
    x.vertices = r.vectors(W + "/vertices");
    std::vector<std::uint32_t> fac;
    const std::size_t nf = r.data(W + "/facets", fac, 3);
    x.facets.resize(nf);
    for (std::size_t f = 0; f < nf; ++f) x.facets[f] = {fac[3 * f], fac[3 * f + 1], fac[3 * f + 2]};
    x.normal = r.vectors(W + "/normal", nf);
    const auto an = r.strings(W + "/attribute_names");
    const auto av = r.column<double>(W + "/attribute_values", an.size());
    for (std::size_t a = 0; a < an.size(); ++a) x.attributes[an[a]] = av[a];
    s.walls.push_back(std::move(x));
  }
  s.wall_travel = r.column<double>(M + "/wall_travel", nw);

  // ---- assignment
  const std::string A = "/assignment";
  for (int t = 0; t < kContactTypes; ++t) {
    s.defaults[t] = read_rule(r, A + "/default_" + std::to_string(t));
    if (s.defaults[t].type != t)
      throw Error("rule '" + A + "/default_" + std::to_string(t) + "': wrong contact type");
  }
  const std::size_t nr = r.attr<std::uint64_t>(A, "rule_count");
  for (std::size_t k = 0; k < nr; ++k) s.rules.push_back(read_rule(r, A + "/rule_" + std::to_string(k)));

  // ---- contacts
  for (const auto& name : r.strings("/contacts/models")) {
    const std::string C = "/contacts/" + name;
    Saved::ContactData cd;
    cd.model = find_model(name, "contacts '" + C + "'");
    for (const auto& o : s.contacts)
      if (o.model == cd.model) throw Error("contacts '" + C + "': model saved twice");
    cd.group = contact_models()[cd.model].make();
    ContactGroupBase& G = *cd.group;
    const std::size_t nc = r.attr<std::uint64_t>(C, "count");
    {  // (the columns of the common data go before the contacts' own state is made)
      const auto id1 = r.column<std::uint64_t>(C + "/id1", nc);
      const auto piece2 = r.column<std::uint64_t>(C + "/piece2", nc);
      const auto type = r.column<std::uint8_t>(C + "/type", nc);
      const auto rule = r.column<std::uint16_t>(C + "/rule", nc);
      const auto pair = r.column<std::uint32_t>(C + "/pair", nc);
      const auto fresh = r.column<std::uint8_t>(C + "/fresh", nc);
      const auto normal = r.vectors(C + "/normal", nc);
      const auto gap = r.column<double>(C + "/gap", nc);
      const auto force = r.vectors(C + "/force", nc);
      const auto moment = r.vectors(C + "/moment", nc);
      G.common.resize(nc);
      for (std::size_t i = 0; i < nc; ++i) {
        ContactCommon& c = G.common[i];
        if (type[i] >= kContactTypes)
          throw Error("dataset '" + C + "/type': invalid contact type " + std::to_string(type[i]));
        const bool rule_ok = rule[i] >= kDefaultRuleBase ? rule[i] - kDefaultRuleBase == type[i]
                                                         : rule[i] < nr;
        if (!rule_ok)
          throw Error("dataset '" + C + "/rule': contact " + std::to_string(i) +
                      " names rule " + std::to_string(rule[i]) + ", which does not exist");
        if (id1[i] > kMaxBallId)
          throw Error("dataset '" + C + "/id1': ball id " + std::to_string(id1[i]) + " is beyond the largest, 2^32 - 1");
        c.id1 = std::uint32_t(id1[i]), c.piece2 = piece2[i], c.type = ContactType(type[i]);
        c.rule = rule[i], c.pair = pair[i], c.fresh = fresh[i] != 0;
        c.normal = normal[i], c.gap = float(gap[i]);  // (exact for files since 2026-12-21: floats saved)
        c.force = force[i], c.moment = moment[i];
      }
    }
    G.resize(nc);
    {
      // (files before 2026-12-21 kept it as the last force computation left it: longer
      // than the contacts after deletions, shorter after creations)
      const auto slip = r.column<std::uint8_t>(C + "/slip_changed");
      for (std::size_t i = 0; i < std::min(nc, slip.size()); ++i) G.common[i].slip_changed = slip[i] != 0;
    }
    const auto& fields = contact_models()[cd.model].fields;
    const auto& efields = contact_models()[cd.model].element_fields;
    // The dashpot forces of a model with dashpots: since format 7 the column dashpot,
    // written while a property set has dashpots; before, the field fd, kept unless
    // every component is +0 (a -0 comes back as it was).
    const bool has_fd = std::any_of(fields.begin(), fields.end(), [](const FieldInfo& f) { return f.name == "fd"; });
    if (version >= 7 && r.exists(C + "/dashpot")) {
      if (!has_fd) throw Error("dataset '" + C + "/dashpot': contact model '" + name + "' has no dashpots");
      G.dashpot = r.vectors(C + "/dashpot", nc);
    } else if (version < 7 && has_fd && r.exists(C + "/fields/fd")) {
      G.dashpot = r.vectors(C + "/fields/fd", nc);
      if (all_plus_zero(G.dashpot)) G.dashpot = std::vector<Vec3>();
    }
    // Every field the model declares must be there, and nothing the model lacks (state
    // the running model could not hold).
    for (const auto& fname : r.strings(C + "/field_names"))
      if (!retired(name, fname)) find_field(cd.model, fname, "contacts '" + C + "'");
    // (format 1 converts its vector columns value by value: not planar)
    const bool convert = version < 2 && name == "flatjoint";
    auto field_column = [&](std::size_t k) {
      return read_column(r, C + "/fields/" + std::string(fields[k].name), fields[k].kind, nc, !convert);
    };
    auto element_column = [&](std::size_t k, std::size_t total) {
      return read_column(r, C + "/elements/" + std::string(efields[k].name), efields[k].kind, total, !convert);
    };
    std::size_t total = 0;  // elements
    if (!efields.empty()) {
      const auto count = r.column<std::uint64_t>(C + "/element_count", nc);
      for (std::size_t i = 0; i < nc; ++i) {
        if (count[i] > std::numeric_limits<std::size_t>::max() - total)
          throw Error("dataset '" + C + "/element_count': the counts overflow");
        total += count[i];
      }
      for (const auto& ename : r.strings(C + "/element_names"))
        if (!retired(name, ename)) field_index(efields, ename, "element field", "contacts '" + C + "'");
      // the columns must hold what the counts say before the elements are made (a
      // damaged count would otherwise ask for any amount of memory)
      for (const auto& f : efields) {
        if (f.derived) continue;
        const std::string path = C + "/elements/" + std::string(f.name);
        const std::size_t rows = r.rows(path, f.kind == FieldKind::Vector ? 3 : 0);
        if (rows != total)
          throw Error("dataset '" + path + "' has " + std::to_string(rows) + " rows, but '" + C +
                      "/element_count' adds up to " + std::to_string(total));
      }
      for (std::size_t i = 0; i < nc; ++i) G.resize_elements(std::uint32_t(i), count[i]);
    }
    if (convert) {
      // format 1: every column is read and converted first, then written
      Columns fcols, ecols;
      const Saved::Column t1 = read_column(r, C + "/fields/fj_t1", FieldKind::Vector, nc, false);
      for (std::size_t k = 0; k < fields.size(); ++k) {
        if (fields[k].derived) continue;
        if (fields[k].name != "fj_t1_local") {
          fcols.emplace_back(k, field_column(k));
          continue;
        }
        Saved::Column local = t1;
        for (std::size_t i = 0; i < nc; ++i) local.put(i, local_t1(t1.at(i), G.common[i]));
        fcols.emplace_back(k, std::move(local));
      }
      for (std::size_t k = 0; k < efields.size(); ++k)
        if (!efields[k].derived) ecols.emplace_back(k, element_column(k, total));
      flatjoint_from_format_1(G, t1, fcols, ecols);
      flatjoint_stiffness_from_format_8(G, fcols, s.balls);
      write_fields(G, fcols);
      for (const auto& [k, c] : ecols) write_elements(G, k, [&c, j = std::size_t(0)]() mutable { return c.at(j++); });
    } else {
      // The shared properties together (one set a contact; their columns are small, one
      // value each in a uniform sample), then each field of the contacts' own state and
      // each element field alone: read, written, freed. (Derived fields are computed
      // from the rest; older files hold some.)
      Columns shared;
      for (std::size_t k = 0; k < fields.size(); ++k)
        if (fields[k].shared) shared.emplace_back(k, field_column(k)), shared.back().second.compress();
      if (version < 9 && name == "flatjoint") flatjoint_stiffness_from_format_8(G, shared, s.balls);
      write_fields(G, shared);
      shared = Columns();
      const bool vector_t1 = version < 10 && name == "flatjoint";
      for (std::size_t k = 0; k < fields.size(); ++k) {
        if (fields[k].shared || fields[k].derived) continue;
        if (vector_t1 && fields[k].name == "fj_t1_local") {
          ColumnParts t1(r, C + "/fields/fj_t1", FieldKind::Vector, nc);
          for (std::size_t i = 0; i < nc; ++i) G.set(std::uint32_t(i), k, local_t1(t1.next(), G.common[i]));
          continue;
        }
        stream_field(G, k, ColumnParts(r, C + "/fields/" + std::string(fields[k].name), fields[k].kind, nc));
      }
      for (std::size_t k = 0; k < efields.size(); ++k)
        if (!efields[k].derived) {
          ColumnParts column(r, C + "/elements/" + std::string(efields[k].name), efields[k].kind, total);
          write_elements(G, k, [&] { return column.next(); });
        }
    }
    s.contacts.push_back(std::move(cd));
  }

  // ---- histories (absent from files written before they existed)
  if (r.exists("/histories")) {
    const std::size_t nh = r.attr<std::uint64_t>("/histories", "count");
    for (std::size_t k = 0; k < nh; ++k) {
      const std::string H = "/histories/" + std::to_string(k);
      if (!r.exists(H)) throw Error("missing group '" + H + "'");
      History h;
      h.name = r.attr<std::string>(H, "name");
      h.probe = r.attr<std::string>(H, "probe");
      h.every = r.attr<std::uint64_t>(H, "every");
      const std::string what = "history '" + h.name + "' ('" + H + "')";
      if (h.name.empty()) throw Error("history '" + H + "': empty name");
      if (h.every == 0) throw Error(what + ": invalid every 0");
      for (const auto& o : s.histories)
        if (o.name == h.name) throw Error(what + ": name used twice");
      if (!h.probe.empty()) {
        try {
          check_probe(h.probe);
        } catch (const Error& e) {
          throw Error(what + ": invalid probe '" + h.probe + "': " + e.what());
        }
      }
      h.steps = r.column<std::uint64_t>(H + "/steps");
      h.times = r.column<double>(H + "/times", h.steps.size());
      h.values = r.column<double>(H + "/values", h.steps.size());
      s.histories.push_back(std::move(h));
    }
  }

  // ---- clumps (absent from files written before they existed)
  if (r.exists("/clumps")) {
    const std::string C = "/clumps";
    const std::size_t nc = r.attr<std::uint64_t>(C, "count");
    const auto count = r.column<std::uint64_t>(C + "/pebble_count", nc);
    std::size_t total = 0;
    for (auto k : count) total += k;
    const auto pebbles = r.column<BallId>(C + "/pebbles", total);
    const auto body = r.vectors(C + "/body", total);
    const auto mass = r.column<double>(C + "/mass", nc);
    const auto inertia = r.vectors(C + "/inertia", nc);
    const auto qw = r.column<double>(C + "/orientation_w", nc);
    const auto qv = r.vectors(C + "/orientation_xyz", nc);
    const auto pos = r.vectors(C + "/pos", nc);
    const auto vel = r.vectors(C + "/vel", nc);
    const auto L = r.vectors(C + "/angular_momentum", nc);
    const auto damp = r.column<double>(C + "/damp", nc);
    // every pebble is a saved ball that names this clump
    std::map<BallId, std::int32_t> clump_of;
    for (std::size_t i = 0; i < n; ++i) clump_of[s.balls.id[i]] = s.balls.clump[i];
    std::size_t j = 0;
    s.clumps.resize(nc);
    for (std::size_t k = 0; k < nc; ++k) {
      Clump& c = s.clumps[k];
      if (count[k] == 0 || !(mass[k] > 0) || !(inertia[k].array() > 0).all())
        throw Error("clump " + std::to_string(k) + " in '" + C + "': no pebbles or no mass");
      for (std::size_t i = 0; i < count[k]; ++i, ++j) {
        const auto it = clump_of.find(pebbles[j]);
        if (it == clump_of.end() || it->second != std::int32_t(k))
          throw Error("clump " + std::to_string(k) + " in '" + C + "': pebble " + std::to_string(pebbles[j]) +
                      " is not a ball of this clump");
        c.pebbles.push_back(pebbles[j]);
        c.body.push_back(body[j]);
      }
      c.mass = mass[k], c.inertia = inertia[k], c.pos = pos[k], c.vel = vel[k], c.L = L[k], c.damp = damp[k];
      c.q = Eigen::Quaterniond(qw[k], qv[k].x(), qv[k].y(), qv[k].z());
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (s.balls.clump[i] >= std::int32_t(s.clumps.size()))
      throw Error("dataset '/balls/clump': ball " + std::to_string(s.balls.id[i]) + " names clump " +
                  std::to_string(s.balls.clump[i]) + ", but the file has " + std::to_string(s.clumps.size()));

  // ---- pressure layers (absent from files written before they were kept)
  if (r.exists("/pressure_layers")) {
    const std::string P = "/pressure_layers";
    const std::size_t np = r.attr<std::uint64_t>(P, "count");
    s.next_pressure_layer_id = int(r.attr<std::int64_t>(P, "next_id"));
    const auto group = r.column<std::uint64_t>(P + "/group", np);
    const auto point = r.vectors(P + "/point", np);
    const auto axis = r.vectors(P + "/axis", np);
    const auto stress = r.column<double>(P + "/stress", np);
    const auto arc = r.column<double>(P + "/arc", np);
    const auto height = r.column<double>(P + "/height", np);
    const auto lo = r.column<std::uint32_t>(P + "/lo_wall", np);
    const auto hi = r.column<std::uint32_t>(P + "/hi_wall", np);
    const auto id = r.column<std::int32_t>(P + "/id", np);
    for (std::size_t k = 0; k < np; ++k) {
      PressureLayer p;
      p.group = group[k], p.point = point[k], p.axis = axis[k], p.stress = stress[k];
      p.arc = arc[k], p.height = height[k], p.lo_wall = lo[k], p.hi_wall = hi[k], p.id = id[k];
      s.pressure_layers.push_back(p);
    }
  }

  // ---- crack records (absent from files written before they existed)
  if (r.exists("/cracks")) {
    const std::string K = "/cracks";
    const std::size_t nk = r.attr<std::uint64_t>(K, "count");
    const auto names = r.strings(K + "/models");
    const auto time = r.column<double>(K + "/time", nk);
    const auto step = r.column<std::uint64_t>(K + "/step", nk);
    const auto pos = r.vectors(K + "/pos", nk);
    const auto normal = r.vectors(K + "/normal", nk);
    const auto size = r.column<double>(K + "/size", nk);
    const auto mode = r.column<std::uint8_t>(K + "/mode", nk);
    const auto type = r.column<std::uint8_t>(K + "/type", nk);
    const auto ball1 = r.column<std::uint64_t>(K + "/ball1", nk);
    const auto piece2 = r.column<std::uint64_t>(K + "/piece2", nk);
    const auto element = r.column<std::int32_t>(K + "/element", nk);
    const auto model = r.column<std::uint8_t>(K + "/model", nk);
    const auto energy = r.column<double>(K + "/energy", nk);
    // Saved model index -> this build's index; only the names in use must be known.
    std::vector<int> map(names.size(), -1);
    s.cracks.resize(nk);
    for (std::size_t i = 0; i < nk; ++i) {
      Crack& c = s.cracks[i];
      c.time = time[i], c.step = step[i], c.pos = pos[i], c.normal = normal[i];
      c.size = size[i], c.mode = mode[i], c.type = ContactType(type[i]);
      c.ball1 = ball1[i], c.piece2 = piece2[i], c.element = element[i];
      c.model = model[i], c.energy = energy[i];
      check_crack(c, i, names.size(), "crack record '" + K + "'");
      int& g = map[c.model];
      if (g < 0) g = find_model(names[c.model], "crack record '" + K + "' " + std::to_string(i));
      c.model = std::uint8_t(g);
    }
  }

  // The detection reference must match the balls, except while a full rebuild is
  // pending (then it is about to be replaced and the model may hold a stale one).
  if (!s.rebuild_pending && s.rebuild_reference.size() != n)
    throw Error("dataset '/model/rebuild_reference' has " +
                std::to_string(s.rebuild_reference.size()) + " rows for " + std::to_string(n) +
                " balls");
  return s;
}

void apply(Model& m, Saved& s) {
  m.gravity = s.gravity;
  m.timestep = s.timestep;
  m.skin = s.skin;
  m.energy_tracking = s.energy_tracking;
  m.reorder_every = s.reorder_every;
  m.domain = s.domain;
  m.rng = s.rng;
  m.group_names.assign(s.group_names);

  m.assignment.clear_rules();
  for (int t = 0; t < kContactTypes; ++t) m.assignment.set_default_rule(ContactType(t), s.defaults[t]);
  for (auto& r : s.rules) m.assignment.add_rule(std::move(r));

  // Balls: the saved columns moved in whole, then checked as creating them would check
  // them (a second copy of every column would add 190 B a ball to the restore's peak).
  Balls& B = m.balls;
  auto& b = s.balls;
  const std::size_t n = b.id.size();
  B.pos = std::move(b.pos);
  B.vel = std::move(b.vel);
  B.spin = std::move(b.spin);
  B.force = std::move(b.force);
  B.moment = std::move(b.moment);
  // no applied load anywhere: the columns stay absent, as in the model that was saved
  if (!all_plus_zero(b.applied_force) || !all_plus_zero(b.applied_moment)) {
    B.applied_force = std::move(b.applied_force);
    B.applied_moment = std::move(b.applied_moment);
  }
  B.disp = std::move(b.disp);
  B.radius = std::move(b.radius);
  B.density = std::move(b.density);
  B.damp = std::move(b.damp);
  B.fix = std::move(b.fix);
  B.flags = std::move(b.flags);
  B.groups = std::move(b.groups);
  B.clump = std::move(b.clump);
  B.adopt(std::move(b.id));
  for (auto& [name, col] : b.attributes) B.attribute(name) = std::move(col);
  B.set_next_id(b.next_id);
  for (std::size_t k = 0; k < b.k_tran.size(); ++k)
    s.least_m_over_k = std::min(s.least_m_over_k, B.least_m_over_k(k, b.k_tran[k], b.k_rot[k]));
  // (an older file saved after fixed steps holds sums of zero: none to go by)
  if (!b.k_tran.empty()) s.stiffness_valid = std::isfinite(s.least_m_over_k);
  // What was not moved in is freed before the pair mapping (the zero applied loads of a
  // model without any: 48 B a ball at the restore's peak).
  b = Saved::BallData();

  // Walls go straight into the list: add_wall would hand out new ids.
  for (auto& x : s.walls) {
    Wall w(x.name, std::move(x.vertices), std::move(x.facets));
    w.id = x.id;
    w.normal = std::move(x.normal);
    w.velocity = x.velocity;
    w.spin = x.spin;
    w.pivot = x.pivot;
    w.force = x.force;
    w.moment = x.moment;
    w.stiffness = x.stiffness;
    w.disp = x.disp;
    w.groups = x.groups;
    w.one_sided = x.one_sided;
    w.attributes = std::move(x.attributes);
    m.walls.push_back(std::move(w));
  }

  for (auto& cd : s.contacts) m.adopt_group(cd.model, std::move(cd.group));

  // While a rebuild is pending the saved reference may be stale (balls added since the
  // last rebuild); the restore's pair mapping then runs at the current positions.
  if (s.rebuild_reference.size() == n) m.rebuild_reference() = std::move(s.rebuild_reference);
  else m.rebuild_reference().set(m.balls.pos);
  m.wall_travel() = std::move(s.wall_travel);
  m.set_measured_dt(s.measured_dt);
  m.set_least_m_over_k(s.least_m_over_k);
#ifdef __GLIBC__
  // The columns read so far are freed but still resident (glibc keeps freed heap memory):
  // handed back before the pair mapping allocates its lists, they no longer add to the
  // restore's peak.
  malloc_trim(0);
#endif
  // (files before format 10 list their pairs in another order: their contacts, restored
  // to rounding anyway, are sorted into this build's)
  m.set_state_after_restore(s.time, s.step, s.dt, s.effective_skin, s.rebuild_count, s.forces_valid,
                            s.stiffness_valid, s.energy, s.next_wall_id, s.seed, s.version >= 10);
  // The restore's detection pass clears the pending flag; the run that was saved would
  // have done a full rebuild (reorder, new reference) at its next force computation.
  if (s.rebuild_pending) m.rules_changed();
  m.cracks = std::move(s.cracks);
  m.clumps = std::move(s.clumps);
  m.restore_pressure_layers(std::move(s.pressure_layers), s.next_pressure_layer_id);
  // After the walls, so that walls named in probes resolve to their ids.
  m.histories.restore(m, std::move(s.histories));
  m.metadata = std::move(s.metadata);
}

}  // namespace

void save_checkpoint(const Model& model, const std::string& path) {
  write_atomically(path, [&](const std::string& tmp) {
    QuietHdf5 quiet;
    Hid file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (!file.valid()) throw Error("cannot create HDF5 file '" + tmp + "'");
    save_all(file.get(), model);
    if (!file.close()) throw Error("cannot close HDF5 file '" + tmp + "'");
  });
}

namespace {

// Opens the checkpoint at `path`, checks that it is one and hands a reader to `read`.
template <class Read>
void read_checkpoint(const std::string& path, const std::string& where, Read read) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw Error(where + ": cannot open: " + (ec ? ec.message() : std::string("no such file")));
  try {
    QuietHdf5 quiet;
    const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
    if (is_hdf5 < 0) throw Error("cannot read the file (unreadable, or a directory)");
    if (is_hdf5 == 0) throw Error("not a Talus checkpoint (not an HDF5 file)");
    Hid file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!file.valid()) throw Error("cannot open the HDF5 file");
    Reader r(file.get());
    if (!r.has_attr("/", "format") || r.attr<std::string>("/", "format") != kFormatName)
      throw Error(std::string("not a Talus checkpoint (no '") + kFormatName +
                  "' format attribute)");
    read(r);
  } catch (const Error& e) {
    throw Error(where + ": " + e.what());
  }
}

}  // namespace

std::map<std::string, std::string> checkpoint_metadata(const std::string& path) {
  std::map<std::string, std::string> md;
  read_checkpoint(path, "checkpoint '" + path + "'", [&](const Reader& r) {
    if (!r.exists("/metadata")) return;
    const auto keys = r.strings("/metadata/keys");
    const auto values = r.strings("/metadata/values", keys.size());
    for (std::size_t k = 0; k < keys.size(); ++k) md[keys[k]] = values[k];
  });
  return md;
}

void restore_checkpoint(Model& model, const std::string& path) {
  const std::string where = "checkpoint '" + path + "'";
  if (model.balls.size() > 0 || !model.walls.empty() || model.contact_count() > 0 ||
      !model.histories.empty() || !model.cracks.empty())
    throw Error(where + ": restore needs a freshly constructed model (this one has " +
                std::to_string(model.balls.size()) + " balls, " +
                std::to_string(model.walls.size()) + " walls, " +
                std::to_string(model.histories.size()) + " histories and " +
                std::to_string(model.cracks.size()) + " crack records)");
  Saved saved;
  read_checkpoint(path, where, [&](const Reader& r) { saved = read_all(r); });
  try {
    apply(model, saved);
  } catch (const Error& e) {
    throw Error(where + ": " + e.what());
  }
  // Free the read buffers and hand the heap they leave back to the system (glibc keeps
  // freed heap memory otherwise: some 120 MB after restoring a CF 3 core; HDF5 its free
  // lists, 2 MB).
  saved = Saved{};
  H5garbage_collect();
#ifdef __GLIBC__
  malloc_trim(0);
#endif
}

}  // namespace talus
