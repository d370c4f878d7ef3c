// Walls: generators, topology, rigid motion and STL import/export.
#include <doctest/doctest.h>

#include "support.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <set>
#include <string>
#include <unistd.h>

#include "core/error.hpp"
#include "core/wall.hpp"
#include "core/wall_generators.hpp"
#include "io/stl.hpp"

using namespace talus;
using namespace talus::test;

namespace {

Vec3 facet_centroid(const Wall& w, std::size_t f) {
  return (w.vertex(f, 0) + w.vertex(f, 1) + w.vertex(f, 2)) / 3.0;
}

double facet_area(const Wall& w, std::size_t f) {
  return 0.5 * (w.vertex(f, 1) - w.vertex(f, 0)).cross(w.vertex(f, 2) - w.vertex(f, 0)).norm();
}

// Every edge has a neighbour that runs it the other way (closed, consistently oriented).
void check_closed(const Wall& w) {
  for (std::size_t f = 0; f < w.facet_count(); ++f)
    for (int k = 0; k < 3; ++k) {
      const std::int32_t g = w.edge_neighbor[f][k];
      REQUIRE(g >= 0);
      REQUIRE(static_cast<std::size_t>(g) != f);
      const auto a = w.facets[f][k], b = w.facets[f][(k + 1) % 3];
      const auto& fg = w.facets[g];
      bool reversed = false;
      for (int j = 0; j < 3; ++j) reversed |= fg[j] == b && fg[(j + 1) % 3] == a;
      CHECK(reversed);
    }
}

// The CSR vertex->facet lists hold exactly the facets that use each vertex.
void check_vertex_facets(const Wall& w) {
  REQUIRE(w.vertex_facet_start.size() == w.vertices.size() + 1);
  for (std::size_t v = 0; v < w.vertices.size(); ++v) {
    std::multiset<std::uint32_t> listed(w.vertex_facet.begin() + w.vertex_facet_start[v],
                                        w.vertex_facet.begin() + w.vertex_facet_start[v + 1]);
    std::multiset<std::uint32_t> expected;
    for (std::size_t f = 0; f < w.facet_count(); ++f)
      for (int k = 0; k < 3; ++k)
        if (w.facets[f][k] == v) expected.insert(static_cast<std::uint32_t>(f));
    CHECK(listed == expected);
  }
}

// A scratch file path unique to this process, removed (with its .tmp) on destruction.
struct TempFile {
  std::string path;
  explicit TempFile(const std::string& stem)
      : path((std::filesystem::temp_directory_path() /
              ("talus_test_" + std::to_string(::getpid()) + "_" + stem))
                 .string()) {}
  ~TempFile() {
    std::remove(path.c_str());
    std::remove((path + ".tmp").c_str());
  }
  void write(const std::string& data) const {
    std::ofstream(path, std::ios::binary) << data;
  }
  std::string read() const {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
};

}  // namespace

TEST_CASE("box: six walls, exact area, inward normals") {
  const Vec3 lo(-1, 0.5, 2), hi(3, 2, 4.5);
  const Vec3 e = hi - lo, centre = 0.5 * (lo + hi);
  const auto walls = make_box("box", lo, hi);
  REQUIRE(walls.size() == 6);
  const char* names[] = {"box.xmin", "box.xmax", "box.ymin", "box.ymax", "box.zmin", "box.zmax"};
  // Expected inward normal of each wall, in the same order.
  const Vec3 inward[] = {Vec3::UnitX(), -Vec3::UnitX(), Vec3::UnitY(),
                         -Vec3::UnitY(), Vec3::UnitZ(), -Vec3::UnitZ()};
  double total = 0;
  for (int s = 0; s < 6; ++s) {
    const Wall& w = walls[s];
    CHECK(w.name == names[s]);
    CHECK(w.facet_count() == 2);
    CHECK(w.vertices.size() == 4);
    for (std::size_t f = 0; f < 2; ++f) {
      CHECK((w.normal[f] - inward[s]).norm() < 1e-15);
      CHECK(w.normal[f].dot(centre - facet_centroid(w, f)) > 0);
    }
    // The two facets share their diagonal.
    CHECK(w.edge_neighbor[0][2] == 1);
    CHECK(w.edge_neighbor[1][0] == 0);
    total += w.area();
  }
  const double exact = 2 * (e.x() * e.y() + e.y() * e.z() + e.z() * e.x());
  CHECK(total == doctest::Approx(exact).epsilon(1e-14).scale(0));
  CHECK(walls[0].area() == doctest::Approx(e.y() * e.z()).epsilon(1e-14).scale(0));
  CHECK(walls[4].area() == doctest::Approx(e.x() * e.y()).epsilon(1e-14).scale(0));
}

TEST_CASE("box: one_wall is a closed mesh of 12 facets on 8 shared vertices") {
  const Vec3 lo(0, 0, 0), hi(1, 2, 3);
  const auto walls = make_box("crate", lo, hi, true);
  REQUIRE(walls.size() == 1);
  const Wall& w = walls[0];
  CHECK(w.name == "crate");
  CHECK(w.facet_count() == 12);
  CHECK(w.vertices.size() == 8);
  CHECK(w.area() == doctest::Approx(2 * (2 + 6 + 3)).epsilon(1e-14).scale(0));
  check_closed(w);
  check_vertex_facets(w);
  CHECK(w.vertex_facet.size() == 36);
  // Every corner touches three faces, so at least three facets.
  for (std::size_t v = 0; v < 8; ++v)
    CHECK(w.vertex_facet_start[v + 1] - w.vertex_facet_start[v] >= 3);
  const Vec3 centre = 0.5 * (lo + hi);
  Vec3 flux = Vec3::Zero();  // sum of area * normal vanishes on a closed surface
  for (std::size_t f = 0; f < w.facet_count(); ++f) {
    CHECK(w.normal[f].dot(centre - facet_centroid(w, f)) > 0);
    flux += facet_area(w, f) * w.normal[f];
  }
  CHECK(flux.norm() < 1e-14);
  CHECK((w.centroid() - centre).norm() < 1e-14);
}

TEST_CASE("box: lo must be below hi") {
  const std::string m = error_of([] { make_box("bin", Vec3(0, 0, 0), Vec3(1, 0, 1)); });
  CHECK(contains(m, "wall 'bin'"));
  CHECK(contains(m, "lo"));
  CHECK(!error_of([] { make_box("bin", Vec3(0, 0, 0), Vec3(1, NAN, 1)); }).empty());
}

TEST_CASE("plane: area size^2 and the given normal") {
  const Vec3 origin(1, -2, 0.5), n = Vec3(1, 2, 3).normalized();
  const double size = 3.5;
  const Wall w = make_plane("slope", origin, Vec3(2, 4, 6), size);  // normalised inside
  CHECK(w.facet_count() == 2);
  CHECK(w.vertices.size() == 4);
  CHECK(w.area() == doctest::Approx(size * size).epsilon(1e-14).scale(0));
  for (const auto& nf : w.normal) CHECK((nf - n).norm() < 1e-14);
  for (const auto& v : w.vertices) {
    CHECK(std::abs(n.dot(v - origin)) < 1e-14);
    CHECK((v - origin).norm() == doctest::Approx(size / std::sqrt(2.0)).epsilon(1e-14).scale(0));
  }
  CHECK((w.centroid() - origin).norm() < 1e-14);
  // Axis-aligned normals too (the tangent basis picks a different helper axis).
  for (const Vec3& a : std::vector<Vec3>{Vec3::UnitX(), Vec3::UnitY(), -Vec3::UnitZ()}) {
    const Wall p = make_plane("p", Vec3::Zero(), a, 2);
    CHECK(p.area() == doctest::Approx(4).epsilon(1e-14).scale(0));
    for (const auto& nf : p.normal) CHECK((nf - a).norm() < 1e-15);
  }
  CHECK(contains(error_of([] { make_plane("flat", Vec3::Zero(), Vec3::Zero(), 1); }), "normal"));
  const std::string m = error_of([] { make_plane("flat", Vec3::Zero(), Vec3::UnitZ(), -1); });
  CHECK(contains(m, "wall 'flat'"));
  CHECK(contains(m, "size"));
}

TEST_CASE("cylinder: lateral area of the inscribed prism, normals and caps") {
  const int n = 24;
  const double r = 0.75, h = 2.5;
  const Vec3 base(1, 2, 3), axis = Vec3(1, 1, 0).normalized();
  const double lateral = n * 2 * r * std::sin(kPi / n) * h;
  const double cap = 0.5 * n * r * r * std::sin(2 * kPi / n);
  // Signed radial component of a point relative to the axis.
  auto radial = [&](const Vec3& p) {
    const Vec3 d = p - base;
    return Vec3(d - d.dot(axis) * axis);
  };

  SUBCASE("inner facing, open") {
    CylinderSpec s;
    s.base = base;
    s.axis = Vec3(2, 2, 0);  // normalised inside
    s.radius = r;
    s.height = h;
    s.resolution = n;
    const Wall w = make_cylinder("vessel", s);
    CHECK(w.facet_count() == 2 * n);
    CHECK(w.vertices.size() == 2 * n);
    CHECK(w.area() == doctest::Approx(lateral).epsilon(1e-13).scale(0));
    for (std::size_t f = 0; f < w.facet_count(); ++f) {
      CHECK(std::abs(w.normal[f].dot(axis)) < 1e-14);
      CHECK(w.normal[f].dot(radial(facet_centroid(w, f))) < 0);  // towards the axis
    }
    for (const auto& v : w.vertices) CHECK(radial(v).norm() == doctest::Approx(r).epsilon(1e-14).scale(0));
    // Open ends: exactly 2n boundary edges (the rims), all the rest shared.
    int boundary = 0;
    for (const auto& e : w.edge_neighbor)
      for (int k = 0; k < 3; ++k) boundary += e[k] < 0;
    CHECK(boundary == 2 * n);
    check_vertex_facets(w);
  }

  SUBCASE("inner facing, capped: caps face inwards and close the mesh") {
    CylinderSpec s{base, axis, r, h, n, true, true, true};
    const Wall w = make_cylinder("vessel", s);
    CHECK(w.facet_count() == 4 * n);
    CHECK(w.vertices.size() == 2 * n + 2);
    CHECK(w.area() == doctest::Approx(lateral + 2 * cap).epsilon(1e-13).scale(0));
    const Vec3 mid = base + 0.5 * h * axis;
    for (std::size_t f = 2 * n; f < 4 * n; ++f) {
      const double along = (facet_centroid(w, f) - base).dot(axis);
      const Vec3 expected = along < 0.5 * h ? axis : Vec3(-axis);  // bottom up, top down
      CHECK((w.normal[f] - expected).norm() < 1e-14);
      CHECK(w.normal[f].dot(mid - facet_centroid(w, f)) > 0);
    }
    check_closed(w);
    check_vertex_facets(w);
  }

  SUBCASE("outer facing, bottom cap only") {
    CylinderSpec s{base, axis, r, h, n, false, true, false};
    const Wall w = make_cylinder("post", s);
    CHECK(w.facet_count() == 3 * n);
    CHECK(w.vertices.size() == 2 * n + 1);
    CHECK(w.area() == doctest::Approx(lateral + cap).epsilon(1e-13).scale(0));
    for (std::size_t f = 0; f < 2 * n; ++f)
      CHECK(w.normal[f].dot(radial(facet_centroid(w, f))) > 0);  // away from the axis
    for (std::size_t f = 2 * n; f < 3 * n; ++f) CHECK((w.normal[f] + axis).norm() < 1e-14);
  }

  SUBCASE("triangular prism, the smallest resolution") {
    CylinderSpec s;
    s.resolution = 3;
    s.cap_top = s.cap_bottom = true;
    s.inner_facing = false;
    const Wall w = make_cylinder("prism", s);
    CHECK(w.area() == doctest::Approx(3 * std::sqrt(3.0) + 2 * 0.75 * std::sqrt(3.0)).epsilon(1e-14).scale(0));
    check_closed(w);
  }

  SUBCASE("invalid inputs name the wall and the key") {
    auto err = [](auto mutate) {
      CylinderSpec s;
      mutate(s);
      return error_of([&] { make_cylinder("tube", s); });
    };
    const std::string m1 = err([](CylinderSpec& s) { s.radius = 0; });
    CHECK(contains(m1, "wall 'tube'"));
    CHECK(contains(m1, "radius"));
    CHECK(contains(err([](CylinderSpec& s) { s.height = NAN; }), "height"));
    CHECK(contains(err([](CylinderSpec& s) { s.resolution = 2; }), "resolution"));
    CHECK(contains(err([](CylinderSpec& s) { s.axis = Vec3::Zero(); }), "axis"));
    CHECK(contains(err([](CylinderSpec& s) { s.base = Vec3(0, INFINITY, 0); }), "base"));
  }
}

TEST_CASE("disk: area of the inscribed polygon and the given normal") {
  const int n = 17;
  const double r = 1.3;
  const Vec3 c(0, 1, -1), nrm = Vec3(0, -3, 4) / 5.0;
  const Wall w = make_disk("lid", c, Vec3(0, -3, 4), r, n);
  CHECK(w.facet_count() == n);
  CHECK(w.vertices.size() == n + 1);
  CHECK(w.area() == doctest::Approx(0.5 * n * r * r * std::sin(2 * kPi / n)).epsilon(1e-14).scale(0));
  for (const auto& nf : w.normal) CHECK((nf - nrm).norm() < 1e-14);
  check_vertex_facets(w);
  // The centre is in every facet; the spokes are shared, the rim is the boundary.
  CHECK(w.vertex_facet_start[n + 1] - w.vertex_facet_start[n] == static_cast<unsigned>(n));
  CHECK(contains(error_of([&] { make_disk("lid", c, nrm, r, 2); }), "resolution"));
  CHECK(contains(error_of([&] { make_disk("lid", c, nrm, 0, 8); }), "radius"));
}

TEST_CASE("polygon: a non-convex L is ear-clipped exactly") {
  // An L of area 3, counter-clockwise about +z; vertex 3 is the reflex corner.
  std::vector<Vec3> L = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};

  SUBCASE("in the xy plane") {
    const Wall w = make_polygon("L", L);
    CHECK(w.facet_count() == 4);
    CHECK(w.vertices.size() == 6);
    CHECK(w.area() == doctest::Approx(3).epsilon(1e-15).scale(0));
    for (const auto& nf : w.normal) CHECK((nf - Vec3::UnitZ()).norm() < 1e-15);
    // Every facet lies inside the L: its centroid is not in the missing square.
    for (std::size_t f = 0; f < w.facet_count(); ++f) {
      const Vec3 g = facet_centroid(w, f);
      CHECK(!(g.x() > 1 && g.y() > 1));
    }
    check_vertex_facets(w);
  }

  SUBCASE("clockwise order flips the normal") {
    std::vector<Vec3> cw(L.rbegin(), L.rend());
    const Wall w = make_polygon("L", cw);
    CHECK(w.area() == doctest::Approx(3).epsilon(1e-15).scale(0));
    for (const auto& nf : w.normal) CHECK((nf + Vec3::UnitZ()).norm() < 1e-15);
  }

  SUBCASE("rotated into a tilted plane") {
    const Mat3 R = Eigen::AngleAxisd(0.7, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
    const Vec3 shift(5, -3, 2);
    std::vector<Vec3> t;
    for (const auto& p : L) t.push_back(R * p + shift);
    const Wall w = make_polygon("tilted", t);
    CHECK(w.facet_count() == 4);
    CHECK(w.area() == doctest::Approx(3).epsilon(1e-14).scale(0));
    const Vec3 expected = R * Vec3::UnitZ();
    for (const auto& nf : w.normal) CHECK((nf - expected).norm() < 1e-14);
  }

  SUBCASE("a comb with many reflex corners") {
    // Three teeth of width 1 and height 2 on a 5 x 1 base: area 5 + 3 * 2 = 11.
    std::vector<Vec3> comb = {{0, 0, 0}, {5, 0, 0}, {5, 3, 0}, {4, 3, 0}, {4, 1, 0},
                              {3, 1, 0}, {3, 3, 0}, {2, 3, 0}, {2, 1, 0}, {1, 1, 0},
                              {1, 3, 0}, {0, 3, 0}};
    const Wall w = make_polygon("comb", comb);
    CHECK(w.facet_count() == comb.size() - 2);
    CHECK(w.area() == doctest::Approx(11).epsilon(1e-15).scale(0));
    for (const auto& nf : w.normal) CHECK((nf - Vec3::UnitZ()).norm() < 1e-15);
  }

  SUBCASE("invalid polygons") {
    CHECK(contains(error_of([] { make_polygon("few", {{0, 0, 0}, {1, 0, 0}}); }), "at least 3"));
    std::vector<Vec3> warped = L;
    warped[4].z() = 1e-3;
    const std::string m = error_of([&] { make_polygon("warped", warped); });
    CHECK(contains(m, "wall 'warped'"));
    CHECK(contains(m, "planar"));
    // A bow tie crosses itself.
    const std::vector<Vec3> bow = {{0, 0, 0}, {2, 1, 0}, {2, 0, 0}, {0, 1.5, 0}};
    CHECK(!error_of([&] { make_polygon("bow", bow); }).empty());
    // Collinear points have no area.
    CHECK(!error_of([] { make_polygon("line", {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}); }).empty());
  }
}

TEST_CASE("Wall::move: spin about a pivot is an exact rotation") {
  Wall w("flap", {{2, 1, 0}, {1, 1, 0}, {1, 1, 1}}, {{{0, 1, 2}}});
  w.pivot = Vec3(1, 1, 0);
  w.spin = Vec3(0, 0, kPi / 2);  // rad/s
  const Vec3 n0 = w.normal[0];
  w.move(1.0);
  CHECK((w.vertices[0] - Vec3(1, 2, 0)).norm() < 1e-12);
  CHECK((w.vertices[1] - Vec3(1, 1, 0)).norm() < 1e-12);  // on the axis: fixed
  CHECK((w.vertices[2] - Vec3(1, 1, 1)).norm() < 1e-12);
  CHECK((w.normal[0] - Vec3(-n0.y(), n0.x(), n0.z())).norm() < 1e-12);
  CHECK((w.pivot - Vec3(1, 1, 0)).norm() == 0);

  // With a velocity too, the pivot travels and the rotation is about its start.
  w.velocity = Vec3(0.5, 0, 0);
  w.move(1.0);
  CHECK((w.vertices[0] - Vec3(0.5, 1, 0)).norm() < 1e-12);  // (1,2) turned to (0,1), then +d
  CHECK((w.pivot - Vec3(1.5, 1, 0)).norm() < 1e-15);
  CHECK((w.disp - Vec3(0.5, 0, 0)).norm() < 1e-15);
  // velocity_at follows the rigid-body field.
  CHECK((w.velocity_at(w.pivot + Vec3(1, 0, 0)) - Vec3(0.5, kPi / 2, 0)).norm() < 1e-15);
}

TEST_CASE("Wall: invalid vertex index or degenerate facet throws") {
  const std::string m1 =
      error_of([] { Wall("bad", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{{0, 1, 3}}}); });
  CHECK(contains(m1, "wall 'bad'"));
  CHECK(contains(m1, "vertex 3"));
  const std::string m2 =
      error_of([] { Wall("flat", {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{{0, 1, 2}}}); });
  CHECK(contains(m2, "wall 'flat'"));
  CHECK(contains(m2, "degenerate"));
  CHECK(!error_of([] { Wall("rep", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{{0, 1, 1}}}); }).empty());
  CHECK(!error_of([] { Wall("none", {{0, 0, 0}}, {}); }).empty());
}

// Facet by facet, the same corner positions in the same order.
static void check_same_facets(const Wall& a, const Wall& b, double tol) {
  REQUIRE(a.facet_count() == b.facet_count());
  REQUIRE(a.vertices.size() == b.vertices.size());
  for (std::size_t f = 0; f < a.facet_count(); ++f)
    for (int k = 0; k < 3; ++k) CHECK((a.vertex(f, k) - b.vertex(f, k)).norm() <= tol);
}

TEST_CASE("STL: ASCII and binary round trips keep welded vertices and facets") {
  SUBCASE("ASCII, a capped cylinder with arbitrary doubles, is exact") {
    CylinderSpec s{Vec3(0.1, -0.2, 0.3), Vec3(0.3, 0.4, 1), 0.37, 1.1, 20, true, true, true};
    const Wall w = make_cylinder("can", s);
    TempFile f("can.stl");
    save_stl_ascii(w, f.path);
    CHECK(f.read().rfind("solid can\n", 0) == 0);
    const Wall r = load_stl("can2", f.path);
    CHECK(r.name == "can2");
    check_same_facets(w, r, 0);
    check_closed(r);
    CHECK(r.area() == doctest::Approx(w.area()).epsilon(1e-14).scale(0));
  }

  SUBCASE("binary, a box with float-exact corners, is exact") {
    const Wall w = make_box("crate", Vec3(-1, -0.5, 0.25), Vec3(2, 1.25, 3), true)[0];
    TempFile f("crate.stl");
    save_stl_binary(w, f.path);
    CHECK(f.read().size() == 84 + 50 * 12);
    const Wall r = load_stl("crate", f.path);
    CHECK(r.vertices.size() == 8);
    check_same_facets(w, r, 0);
    check_closed(r);
    check_vertex_facets(r);
  }

  SUBCASE("binary, a cylinder, to single precision") {
    CylinderSpec s{Vec3(0.1, -0.2, 0.3), Vec3(0, 0, 1), 0.5, 1, 32, false, true, false};
    const Wall w = make_cylinder("post", s);
    TempFile f("post.stl");
    save_stl_binary(w, f.path);
    const Wall r = load_stl("post", f.path);
    check_same_facets(w, r, 1e-7);
    for (std::size_t i = 0; i < w.facet_count(); ++i)
      CHECK((w.normal[i] - r.normal[i]).norm() < 1e-5);
  }

  SUBCASE("saving replaces the file and leaves no .tmp behind") {
    TempFile f("replace.stl");
    f.write("old contents");
    save_stl_ascii(make_plane("p", Vec3::Zero(), Vec3::UnitZ(), 1), f.path);
    CHECK(contains(f.read(), "endsolid p"));
    CHECK(!std::filesystem::exists(f.path + ".tmp"));
  }
}

TEST_CASE("STL: welding merges raw triangles and drops degenerate ones") {
  // A unit square as two raw triangles (duplicated corners, one off by 1e-13), plus a
  // zero-area triangle and one that collapses once welded.
  const std::string text =
      "solid square\n"
      "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 1 1 0\n"
      " endloop\nendfacet\n"
      "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1.0000000000001 1 0\n"
      "  vertex 0 1 0\n endloop\nendfacet\n"
      "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 0.5 0 0\n  vertex 1 0 0\n"
      " endloop\nendfacet\n"
      "facet normal 0 0 1\n outer loop\n  vertex 0 1 0\n  vertex 0 1.0000000000001 0\n"
      "  vertex 1 1 0\n endloop\nendfacet\n"
      "endsolid square\n";
  TempFile f("square.stl");
  f.write(text);
  const Wall w = load_stl("square", f.path);
  CHECK(w.facet_count() == 2);
  CHECK(w.vertices.size() == 4);  // the collinear triangle's midpoint is dropped too
  CHECK(w.area() == doctest::Approx(1).epsilon(1e-12).scale(0));
  CHECK(w.edge_neighbor[0][2] == 1);  // the diagonal is shared
  for (const auto& n : w.normal) CHECK((n - Vec3::UnitZ()).norm() < 1e-12);

  // With a zero tolerance only bit-identical points merge: the 1e-13 offset survives.
  const Wall exact = load_stl("square", f.path, 0);
  // The last triangle is then a 1e-13-tall sliver, still dropped as degenerate.
  CHECK(exact.facet_count() == 2);
  CHECK(exact.vertices.size() == 5);
  CHECK(exact.edge_neighbor[0][2] == -1);  // the diagonal ends differ: no longer shared
}

TEST_CASE("STL: welding with a tolerance joins jittered copies across grid cells") {
  // A 12 x 12 triangulated sheet written as raw triangles, every copy of a corner moved
  // by up to 3e-5 on each axis; a 1e-4 tolerance must rejoin all copies of each corner.
  const int m = 12;
  const double h = 0.1, jitter = 3e-5, tol = 1e-4;
  std::uint64_t state = 12345;
  auto rnd = [&state] {  // uniform in [-1, 1), deterministic
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) / 4503599627370496.0 - 1.0;
  };
  auto corner = [&](int i, int j) {
    return Vec3(i * h + jitter * rnd(), j * h + jitter * rnd(), 0.5 + jitter * rnd());
  };
  std::string text = "solid sheet\n";
  char buf[128];
  auto tri = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
    text += "facet normal 0 0 1\nouter loop\n";
    for (const Vec3* p : {&a, &b, &c}) {
      std::snprintf(buf, sizeof buf, "vertex %.17g %.17g %.17g\n", p->x(), p->y(), p->z());
      text += buf;
    }
    text += "endloop\nendfacet\n";
  };
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      tri(corner(i, j), corner(i + 1, j), corner(i + 1, j + 1));
      tri(corner(i, j), corner(i + 1, j + 1), corner(i, j + 1));
    }
  text += "endsolid sheet\n";
  TempFile f("sheet.stl");
  f.write(text);
  const Wall w = load_stl("sheet", f.path, tol);
  CHECK(w.facet_count() == 2 * m * m);
  CHECK(w.vertices.size() == (m + 1) * (m + 1));
  for (const auto& v : w.vertices) {
    const Vec3 grid(std::round(v.x() / h) * h, std::round(v.y() / h) * h, 0.5);
    CHECK((v - grid).cwiseAbs().maxCoeff() <= jitter);
  }
  int boundary = 0;  // only the sheet's rim is open: 4 m edges
  for (const auto& e : w.edge_neighbor)
    for (int k = 0; k < 3; ++k) boundary += e[k] < 0;
  CHECK(boundary == 4 * m);
  // The default tolerance (1e-9 of the diagonal) keeps the jittered copies apart.
  CHECK(load_stl("sheet", f.path).vertices.size() == 6 * m * m);
}

TEST_CASE("STL: corrupt files give errors naming the file and the reason") {
  SUBCASE("missing file") {
    const std::string path = "/nonexistent/talus/none.stl";
    const std::string m = error_of([&] { load_stl("x", path); });
    CHECK(contains(m, path));
    CHECK(contains(m, "cannot open"));
  }
  SUBCASE("truncated binary") {
    TempFile f("cut.stl");
    save_stl_binary(make_box("b", Vec3::Zero(), Vec3::Ones(), true)[0], f.path);
    const std::string full = f.read();
    f.write(full.substr(0, full.size() - 10));
    const std::string m = error_of([&] { load_stl("b", f.path); });
    CHECK(contains(m, f.path));
    CHECK(contains(m, "truncated"));
    f.write(full.substr(0, 40));
    CHECK(contains(error_of([&] { load_stl("b", f.path); }), f.path));
  }
  SUBCASE("malformed ASCII line") {
    TempFile f("bad.stl");
    f.write("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 zero\nvertex 1 0 0\n"
            "vertex 0 1 0\nendloop\nendfacet\nendsolid t\n");
    const std::string m = error_of([&] { load_stl("t", f.path); });
    CHECK(contains(m, f.path));
    CHECK(contains(m, "line 4"));
    f.write("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n");
    CHECK(contains(error_of([&] { load_stl("t", f.path); }), "line 6"));
    f.write("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n");
    CHECK(contains(error_of([&] { load_stl("t", f.path); }), "truncated"));
  }
  SUBCASE("non-finite coordinates") {
    TempFile f("nan.stl");
    f.write("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex nan 0 0\n"
            "vertex 0 1 0\nendloop\nendfacet\nendsolid t\n");
    const std::string m = error_of([&] { load_stl("t", f.path); });
    CHECK(contains(m, f.path));
    CHECK(contains(m, "line 5"));
    CHECK(contains(m, "non-finite"));
    // The same in a binary file: poke an infinity into the first vertex's x.
    save_stl_binary(make_plane("p", Vec3::Zero(), Vec3::UnitZ(), 1), f.path);
    std::string bin = f.read();
    const float inf = INFINITY;
    std::memcpy(&bin[84 + 12], &inf, 4);  // little-endian hosts only, as is this test
    f.write(bin);
    const std::string mb = error_of([&] { load_stl("p", f.path); });
    CHECK(contains(mb, f.path));
    CHECK(contains(mb, "non-finite"));
  }
  SUBCASE("neither ASCII nor binary") {
    TempFile f("junk.stl");
    f.write("hello");
    CHECK(contains(error_of([&] { load_stl("j", f.path); }), f.path));
  }
}
