#include "io/stl.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "core/error.hpp"

namespace talus {

namespace {

using Facet = std::array<std::uint32_t, 3>;
using Triangle = std::array<Vec3, 3>;

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw Error("STL file '" + path + "': " + why);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot open (") + std::strerror(errno) + ")");
  // One bulk read: STL files can be hundreds of MB.
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) fail(path, "cannot determine the file size");
  in.seekg(0, std::ios::beg);
  std::string data(static_cast<std::size_t>(size), '\0');
  in.read(data.data(), size);
  if (in.gcount() != size) fail(path, "read error");
  return data;
}

// Little-endian field access, independent of the host byte order.
std::uint32_t get_u32(const std::string& d, std::size_t at) {
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(d[at + k]);
  return v;
}
float get_f32(const std::string& d, std::size_t at) {
  const std::uint32_t bits = get_u32(d, at);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}
void put_u32(std::string& out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
}
void put_f32(std::string& out, double x) {
  const float f = static_cast<float>(x);
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  put_u32(out, bits);
}

constexpr std::size_t kHeader = 84, kRecord = 50;

std::vector<Triangle> parse_binary(const std::string& path, const std::string& d) {
  const std::uint32_t n = get_u32(d, 80);
  std::vector<Triangle> tris(n);
  for (std::uint32_t t = 0; t < n; ++t) {
    const std::size_t at = kHeader + kRecord * static_cast<std::size_t>(t) + 12;  // skip normal
    for (int k = 0; k < 3; ++k) {
      Vec3 p(get_f32(d, at + 12 * k), get_f32(d, at + 12 * k + 4), get_f32(d, at + 12 * k + 8));
      if (!p.allFinite())
        fail(path, "triangle " + std::to_string(t) + " vertex " + std::to_string(k) +
                       " has non-finite coordinates " + format_value(p));
      tris[t][k] = p;
    }
  }
  return tris;
}

bool keyword_is(std::string_view tok, std::string_view kw) {
  return tok.size() == kw.size() &&
         std::equal(tok.begin(), tok.end(), kw.begin(), [](char a, char b) {
           return std::tolower(static_cast<unsigned char>(a)) == b;
         });
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> tok;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t s = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > s) tok.push_back(line.substr(s, i - s));
  }
  return tok;
}

bool parse_number(std::string_view s, double& v) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);  // from_chars rejects a '+' sign
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::vector<Triangle> parse_ascii(const std::string& path, const std::string& d) {
  enum class State { outside, solid, facet, loop, endloop };
  State st = State::outside;
  std::vector<Triangle> tris;
  Triangle cur;
  int nv = 0;
  std::size_t lineno = 0, pos = 0;
  auto bad = [&](const std::string& expected, std::string_view line) {
    std::string shown(line.substr(0, 80));
    fail(path, "line " + std::to_string(lineno) + ": expected " + expected + ", got '" +
                   shown + "'");
  };
  while (pos < d.size()) {
    std::size_t end = d.find('\n', pos);
    if (end == std::string::npos) end = d.size();
    std::string_view line(d.data() + pos, end - pos);
    pos = end + 1;
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const auto tok = split(line);
    if (tok.empty()) continue;
    switch (st) {
      case State::outside:
        if (!keyword_is(tok[0], "solid")) bad("'solid'", line);
        st = State::solid;
        break;
      case State::solid:
        if (keyword_is(tok[0], "endsolid")) {
          st = State::outside;
        } else {
          double x;
          if (tok.size() != 5 || !keyword_is(tok[0], "facet") || !keyword_is(tok[1], "normal") ||
              !parse_number(tok[2], x) || !parse_number(tok[3], x) || !parse_number(tok[4], x))
            bad("'facet normal nx ny nz' or 'endsolid'", line);
          st = State::facet;
        }
        break;
      case State::facet:
        if (tok.size() != 2 || !keyword_is(tok[0], "outer") || !keyword_is(tok[1], "loop"))
          bad("'outer loop'", line);
        st = State::loop;
        nv = 0;
        break;
      case State::loop:
        if (keyword_is(tok[0], "endloop") && tok.size() == 1) {
          if (nv != 3)
            fail(path, "line " + std::to_string(lineno) + ": facet has " + std::to_string(nv) +
                           " vertices, STL facets must have 3");
          tris.push_back(cur);
          st = State::endloop;
        } else {
          Vec3 p;
          if (tok.size() != 4 || !keyword_is(tok[0], "vertex") || !parse_number(tok[1], p.x()) ||
              !parse_number(tok[2], p.y()) || !parse_number(tok[3], p.z()))
            bad("'vertex x y z' or 'endloop'", line);
          if (!p.allFinite())
            fail(path, "line " + std::to_string(lineno) + ": non-finite vertex coordinates " +
                           format_value(p));
          if (nv == 3)
            fail(path, "line " + std::to_string(lineno) +
                           ": facet has more than 3 vertices, STL facets must have 3");
          cur[nv++] = p;
        }
        break;
      case State::endloop:
        if (tok.size() != 1 || !keyword_is(tok[0], "endfacet")) bad("'endfacet'", line);
        st = State::solid;
        break;
    }
  }
  // A missing final "endsolid" is tolerated; a facet cut off midway is not.
  if (st == State::facet || st == State::loop || st == State::endloop)
    fail(path, "unexpected end of file inside a facet (line " + std::to_string(lineno) +
                   "); the file looks truncated");
  if (lineno == 0) fail(path, "file is empty");
  return tris;
}

struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey&) const = default;
};
struct CellHash {
  std::size_t operator()(const CellKey& k) const {
    std::uint64_t h = static_cast<std::uint64_t>(k.x) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint64_t>(k.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(k.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

// Merges points closer than tol, keeping the nearest earlier vertex. A hash grid of the
// welded vertices with cells 8 tol wide: a match lies in the point's cell or, only when
// the point is within tol of a cell face, across that face, so most points probe one
// cell. Welded vertices are > tol apart, so a cell holds a bounded number: O(n) expected.
void weld(const std::vector<Triangle>& tris, double tol, std::vector<Vec3>& verts,
          std::vector<Facet>& index) {
  Vec3 lo = tris[0][0], hi = tris[0][0];
  for (const auto& t : tris)
    for (const auto& p : t) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  const double diag = (hi - lo).norm();
  if (tol < 0) tol = 1e-9 * diag;
  // The floor keeps cell indices small (< 1e12) so that the fractional position in a
  // cell is accurate to ~1e-4, well inside the 1e-3 margin used below.
  double cell = std::max(8 * tol, 1e-12 * diag);
  if (!(cell > 0) || !std::isfinite(cell)) cell = 1;
  const double reach = tol / cell + 1e-3;  // cell fraction within which a face is probed
  const double tol2 = tol * tol;
  std::unordered_map<CellKey, std::uint32_t, CellHash> head;  // last vertex in a cell
  head.reserve(3 * tris.size());
  std::vector<std::uint32_t> next;  // chain of vertices within a cell
  constexpr std::uint32_t kNone = ~std::uint32_t{0};
  index.resize(tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = tris[t][k];
      std::int64_t c[3];
      int from[3], to[3];
      for (int i = 0; i < 3; ++i) {
        const double g = (p[i] - lo[i]) / cell, fl = std::floor(g), frac = g - fl;
        c[i] = static_cast<std::int64_t>(fl);
        from[i] = tol > 0 && frac <= reach ? -1 : 0;
        to[i] = tol > 0 && frac >= 1 - reach ? 1 : 0;
      }
      std::uint32_t best = kNone;
      double best_d2 = tol2;
      for (int dx = from[0]; dx <= to[0]; ++dx)
        for (int dy = from[1]; dy <= to[1]; ++dy)
          for (int dz = from[2]; dz <= to[2]; ++dz) {
            const auto it = head.find({c[0] + dx, c[1] + dy, c[2] + dz});
            if (it == head.end()) continue;
            for (std::uint32_t v = it->second; v != kNone; v = next[v]) {
              const double d2 = (verts[v] - p).squaredNorm();
              // The nearest match, lowest index on ties, so the result is order-stable.
              if (d2 < best_d2 || (d2 == best_d2 && v < best)) {
                best = v;
                best_d2 = d2;
              }
            }
          }
      if (best == kNone) {
        best = static_cast<std::uint32_t>(verts.size());
        verts.push_back(p);
        auto [it, inserted] = head.try_emplace(CellKey{c[0], c[1], c[2]}, best);
        next.push_back(inserted ? kNone : it->second);
        if (!inserted) it->second = best;
      }
      index[t][k] = best;
    }
}

void write_atomic(const std::string& path, const std::string& data) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail(tmp, std::string("cannot create (") + std::strerror(errno) + ")");
    out.write(data.data(), static_cast<std::streamsize>(data.size()));
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      fail(tmp, "write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    fail(path, "cannot rename " + tmp + " into place (" + why + ")");
  }
}

// The facet normal from the vertices, so a file stays consistent even if the cached
// normals were not refreshed.
Vec3 facet_normal(const Wall& w, std::size_t f) {
  const Vec3 c = (w.vertex(f, 1) - w.vertex(f, 0)).cross(w.vertex(f, 2) - w.vertex(f, 0));
  const double len = c.norm();
  return len > 0 ? Vec3(c / len) : Vec3::Zero();
}

}  // namespace

Wall load_stl(const std::string& name, const std::string& path, double weld_tolerance) {
  if (!std::isfinite(weld_tolerance))
    fail(path, "invalid weld tolerance " + format_value(weld_tolerance) +
                   " (must be finite; a negative value selects the default)");
  const std::string d = read_file(path);
  if (d.empty()) fail(path, "file is empty");

  std::vector<Triangle> tris;
  const bool sized_binary =
      d.size() >= kHeader && d.size() == kHeader + kRecord * std::uint64_t{get_u32(d, 80)};
  if (sized_binary) {
    tris = parse_binary(path, d);
  } else {
    const std::size_t s = d.find_first_not_of(" \t\r\n");
    // Some binary exporters start the header with "solid" too; NUL bytes betray them.
    const bool looks_ascii = s != std::string::npos && d.compare(s, 5, "solid") == 0 &&
                             d.find('\0', 0) >= std::min<std::size_t>(d.size(), 512);
    if (looks_ascii) {
      tris = parse_ascii(path, d);
    } else if (d.size() < kHeader) {
      fail(path, "not an ASCII STL (does not start with 'solid') and too short for a binary "
                 "STL (" + std::to_string(d.size()) + " bytes, the header alone is 84)");
    } else {
      const std::uint64_t want = kHeader + kRecord * std::uint64_t{get_u32(d, 80)};
      fail(path, std::string(d.size() < want ? "truncated binary STL" : "corrupt binary STL") +
                     ": the header announces " + std::to_string(get_u32(d, 80)) +
                     " triangles (" + std::to_string(want) + " bytes) but the file has " +
                     std::to_string(d.size()) + " bytes");
    }
  }
  if (tris.empty()) fail(path, "contains no triangles");

  std::vector<Vec3> raw_verts;
  std::vector<Facet> raw_facets;
  weld(tris, weld_tolerance, raw_verts, raw_facets);

  // Drop triangles that welding collapsed or that are flat slivers (height below 1e-12 of
  // the longest edge): their normals would be noise. Then keep only vertices still used.
  std::vector<Facet> facets;
  facets.reserve(raw_facets.size());
  for (const auto& f : raw_facets) {
    if (f[0] == f[1] || f[1] == f[2] || f[2] == f[0]) continue;
    const Vec3 &a = raw_verts[f[0]], &b = raw_verts[f[1]], &c = raw_verts[f[2]];
    const double e2 =
        std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    if (!((b - a).cross(c - a).norm() > 1e-12 * e2)) continue;
    facets.push_back(f);
  }
  if (facets.empty()) fail(path, "all " + std::to_string(tris.size()) +
                                     " triangles are degenerate (zero area)");
  constexpr std::uint32_t kUnused = ~std::uint32_t{0};
  std::vector<std::uint32_t> remap(raw_verts.size(), kUnused);
  std::vector<Vec3> verts;
  for (auto& f : facets)
    for (auto& v : f) {
      if (remap[v] == kUnused) {
        remap[v] = static_cast<std::uint32_t>(verts.size());
        verts.push_back(raw_verts[v]);
      }
      v = remap[v];
    }
  return Wall(name, std::move(verts), std::move(facets));
}

void save_stl_ascii(const Wall& wall, const std::string& path) {
  std::string solid = wall.name.empty() ? std::string("talus") : wall.name;
  for (char& c : solid)
    if (std::iscntrl(static_cast<unsigned char>(c))) c = '_';  // keep the name on one line
  std::string out = "solid " + solid + "\n";
  char buf[160];
  // %.17g round-trips every double exactly.
  for (std::size_t f = 0; f < wall.facet_count(); ++f) {
    const Vec3 n = facet_normal(wall, f);
    std::snprintf(buf, sizeof buf, "  facet normal %.17g %.17g %.17g\n    outer loop\n", n.x(),
                  n.y(), n.z());
    out += buf;
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = wall.vertex(f, k);
      std::snprintf(buf, sizeof buf, "      vertex %.17g %.17g %.17g\n", p.x(), p.y(), p.z());
      out += buf;
    }
    out += "    endloop\n  endfacet\n";
  }
  out += "endsolid " + solid + "\n";
  write_atomic(path, out);
}

void save_stl_binary(const Wall& wall, const std::string& path) {
  if (wall.facet_count() > 0xffffffffu)
    fail(path, "too many facets for a binary STL (" + std::to_string(wall.facet_count()) + ")");
  // The header must not start with "solid", or readers may take the file for ASCII.
  std::string header = "talus wall " + wall.name;
  header.resize(80, '\0');
  std::string out = header;
  out.reserve(kHeader + kRecord * wall.facet_count());
  put_u32(out, static_cast<std::uint32_t>(wall.facet_count()));
  for (std::size_t f = 0; f < wall.facet_count(); ++f) {
    const Vec3 n = facet_normal(wall, f);
    for (int i = 0; i < 3; ++i) put_f32(out, n[i]);
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) put_f32(out, wall.vertex(f, k)[i]);
    out.push_back('\0');  // attribute byte count, unused
    out.push_back('\0');
  }
  write_atomic(path, out);
}

}  // namespace talus
