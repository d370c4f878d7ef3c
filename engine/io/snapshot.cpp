#include "io/snapshot.hpp"

#include <hdf5.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "core/error.hpp"
#include "core/model.hpp"
#include "io/atomic_file.hpp"
#include "io/hdf5_handle.hpp"

namespace talus {

namespace {

void make_group(hid_t f, const char* path) {
  Hid g{H5Gcreate2(f, path, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose};
  if (g.get() < 0) throw Error(std::string("cannot create group '") + path + "'");
}

// A rows x cols dataset (cols 0: one-dimensional) of `type` from `v`.
void put(hid_t f, const std::string& path, hid_t type, const void* v, std::size_t rows,
         std::size_t cols = 0) {
  const hsize_t dims[2] = {hsize_t(rows), hsize_t(cols)};
  Hid space{H5Screate_simple(cols ? 2 : 1, dims, nullptr), H5Sclose};
  Hid d{H5Dcreate2(f, path.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
           H5Dclose};
  if (space.get() < 0 || d.get() < 0) throw Error("cannot create dataset '" + path + "'");
  if (rows * (cols ? cols : 1) > 0 && H5Dwrite(d.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0)
    throw Error("cannot write dataset '" + path + "'");
}

void put_vectors(hid_t f, const std::string& path, const std::vector<Vec3>& v) {
  std::vector<double> flat(3 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k) flat[3 * i + k] = v[i][k];
  put(f, path, H5T_NATIVE_DOUBLE, flat.data(), v.size(), 3);
}

// Shortest text that reads back as the same double, so the XDMF times equal model.time().
std::string exact(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

SnapshotWriter::SnapshotWriter(std::string dir, std::string basename)
    : dir_(std::move(dir)), base_(std::move(basename)) {
  if (base_.empty() || base_.find('/') != std::string::npos)
    throw Error("snapshot: invalid basename '" + base_ + "' (must be a non-empty file name)");
  if (dir_.empty()) dir_.push_back('.');  // the working directory
}

std::string SnapshotWriter::h5_name(std::size_t k) const {
  char num[32];
  std::snprintf(num, sizeof num, "%05zu", k);
  return base_ + "_" + num + ".h5";
}

std::string SnapshotWriter::h5_path(std::size_t k) const {
  return (std::filesystem::path(dir_) / h5_name(k)).string();
}

std::string SnapshotWriter::xdmf_path() const {
  return (std::filesystem::path(dir_) / (base_ + ".xdmf")).string();
}

void SnapshotWriter::write(const Model& m) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw Error("snapshot: cannot create directory '" + dir_ + "': " + ec.message());

  const Balls& B = m.balls;
  Frame fr;
  fr.file = h5_name(frames_.size());
  fr.time = m.time();
  fr.balls = B.size();

  // Walls: every facet as a triangle into one vertex list.
  std::vector<Vec3> wv;
  std::vector<std::int64_t> tri;
  std::vector<std::uint32_t> tri_wall;
  for (const Wall& w : m.walls) {
    const std::int64_t base = std::int64_t(wv.size());
    wv.insert(wv.end(), w.vertices.begin(), w.vertices.end());
    for (const auto& f : w.facets) {
      for (int k = 0; k < 3; ++k) tri.push_back(base + f[k]);
      tri_wall.push_back(w.id);
    }
  }
  fr.wall_vertices = wv.size();
  fr.triangles = tri_wall.size();

  // Contacts: a line from piece 1 to piece 2 (its image nearest piece 1).
  const PeriodicCell cell = m.domain.cell();
  std::vector<Vec3> cp, cf;
  std::vector<double> fn;
  std::vector<std::int32_t> cmodel;
  for (std::size_t g = 0; g < m.model_count(); ++g) {
    const ContactGroupBase& G = m.group(std::uint8_t(g));
    for (const ContactCommon& c : G.common) {
      const auto s1 = B.find(c.id1);
      if (!s1) continue;
      Vec3 p2 = contact_point(c, B.pos[*s1], B.radius[*s1]);
      if (c.type == ContactType::BallBall) {
        const auto s2 = B.find(c.piece2);
        if (!s2) continue;
        p2 = B.pos[*s2] + cell.image_shift(B.pos[*s2] - B.pos[*s1]);
      }
      cp.push_back(B.pos[*s1]);
      cp.push_back(p2);
      cf.push_back(c.force);
      fn.push_back(std::abs(c.force.dot(c.normal)));
      cmodel.push_back(std::int32_t(g));
    }
  }
  fr.contacts = cf.size();

  // Cracks: a disc per record, a fan of triangles around its centre. The rim is spanned
  // by two unit vectors orthogonal to the normal and to each other.
  const std::size_t nk = m.cracks.size(), ns = kCrackSegments;
  std::vector<Vec3> kv;
  std::vector<std::int64_t> ktri;
  std::vector<std::int32_t> kmode;
  std::vector<double> ktime;
  std::vector<std::uint64_t> kindex;
  kv.reserve(nk * (ns + 1));
  ktri.reserve(3 * nk * ns);
  for (std::size_t i = 0; i < nk; ++i) {
    const Crack& c = m.cracks[i];
    const double len = c.normal.norm();
    const Vec3 n = len > 0 && std::isfinite(len) ? Vec3(c.normal / len) : Vec3(Vec3::UnitX());
    // The axis least aligned with n gives a well-conditioned first in-plane direction.
    Eigen::Index a = 0;
    n.cwiseAbs().minCoeff(&a);
    const Vec3 u = n.cross(Vec3::Unit(a)).normalized();
    const Vec3 v = n.cross(u);
    const std::int64_t base = std::int64_t(kv.size());
    kv.push_back(c.pos);
    for (std::size_t k = 0; k < ns; ++k) {
      const double t = 2 * kPi * double(k) / double(ns);
      kv.push_back(c.pos + c.size * (std::cos(t) * u + std::sin(t) * v));
    }
    for (std::size_t k = 0; k < ns; ++k) {
      ktri.push_back(base);
      ktri.push_back(base + 1 + std::int64_t(k));
      ktri.push_back(base + 1 + std::int64_t((k + 1) % ns));
      kmode.push_back(c.mode);
      ktime.push_back(c.time);
      kindex.push_back(i);
    }
  }
  fr.cracks = nk;

  const std::string h5 = h5_path(frames_.size());
  write_atomically(h5, [&](const std::string& tmp) {
    QuietHdf5 quiet;
    Hid f{H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose};
    if (f.get() < 0) throw Error("cannot create HDF5 file '" + tmp + "'");
    make_group(f.get(), "/balls");
    put_vectors(f.get(), "/balls/position", B.pos);
    put(f.get(), "/balls/radius", H5T_NATIVE_DOUBLE, B.radius.data(), B.size());
    put_vectors(f.get(), "/balls/velocity", B.vel);
    put_vectors(f.get(), "/balls/displacement", B.disp);
    put(f.get(), "/balls/id", H5T_NATIVE_UINT64, B.id.data(), B.size());
    put(f.get(), "/balls/groups", H5T_NATIVE_UINT64, B.groups.data(), B.size());
    std::vector<std::int64_t> conn(B.size());
    for (std::size_t i = 0; i < conn.size(); ++i) conn[i] = std::int64_t(i);
    put(f.get(), "/balls/connectivity", H5T_NATIVE_INT64, conn.data(), conn.size());
    make_group(f.get(), "/walls");
    put_vectors(f.get(), "/walls/vertices", wv);
    put(f.get(), "/walls/connectivity", H5T_NATIVE_INT64, tri.data(), tri_wall.size(), 3);
    put(f.get(), "/walls/wall_id", H5T_NATIVE_UINT32, tri_wall.data(), tri_wall.size());
    make_group(f.get(), "/contacts");
    put_vectors(f.get(), "/contacts/points", cp);
    std::vector<std::int64_t> lines(cp.size());
    for (std::size_t i = 0; i < lines.size(); ++i) lines[i] = std::int64_t(i);
    put(f.get(), "/contacts/connectivity", H5T_NATIVE_INT64, lines.data(), cf.size(), 2);
    put_vectors(f.get(), "/contacts/force", cf);
    put(f.get(), "/contacts/normal_force", H5T_NATIVE_DOUBLE, fn.data(), fn.size());
    put(f.get(), "/contacts/model", H5T_NATIVE_INT32, cmodel.data(), cmodel.size());
    make_group(f.get(), "/cracks");
    put_vectors(f.get(), "/cracks/vertices", kv);
    put(f.get(), "/cracks/connectivity", H5T_NATIVE_INT64, ktri.data(), kmode.size(), 3);
    put(f.get(), "/cracks/mode", H5T_NATIVE_INT32, kmode.data(), kmode.size());
    put(f.get(), "/cracks/time", H5T_NATIVE_DOUBLE, ktime.data(), ktime.size());
    put(f.get(), "/cracks/index", H5T_NATIVE_UINT64, kindex.data(), kindex.size());
    if (!f.close()) throw Error("cannot close HDF5 file '" + tmp + "'");
  });
  frames_.push_back(fr);
  try {
    write_text_atomically(xdmf_path(), xdmf_text());
  } catch (...) {
    frames_.pop_back();  // so a retry rewrites the same snapshot number
    throw;
  }
}

std::string SnapshotWriter::xdmf_text() const {
  std::string x;
  auto item = [&](const std::string& file, const std::string& dims, const char* type,
                  int precision, const char* dataset) {
    x += "            <DataItem Dimensions=\"" + dims + "\" NumberType=\"" + type +
         "\" Precision=\"" + std::to_string(precision) + "\" Format=\"HDF\">" + file + ":" +
         dataset + "</DataItem>\n";
  };
  auto attribute = [&](const std::string& file, const char* name, bool vector, bool cell,
                       const std::string& n, const char* type, int precision,
                       const char* dataset) {
    x += std::string("          <Attribute Name=\"") + name + "\" AttributeType=\"" +
         (vector ? "Vector" : "Scalar") + "\" Center=\"" + (cell ? "Cell" : "Node") + "\">\n";
    item(file, vector ? n + " 3" : n, type, precision, dataset);
    x += "          </Attribute>\n";
  };
  x += "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n";
  x += "<Xdmf Version=\"3.0\">\n  <Domain>\n";
  x += "    <Grid Name=\"" + xml_escape(base_) +
       "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < frames_.size(); ++k) {
    const Frame& f = frames_[k];
    const std::string file = xml_escape(f.file);
    x += "      <Grid Name=\"snapshot " + std::to_string(k) +
         "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n";
    x += "        <Time Value=\"" + exact(f.time) + "\"/>\n";
    if (f.balls > 0) {
      const std::string n = std::to_string(f.balls);
      x += "        <Grid Name=\"balls\" GridType=\"Uniform\">\n";
      x += "          <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + n +
           "\" NodesPerElement=\"1\">\n";
      item(file, n, "Int", 8, "/balls/connectivity");
      x += "          </Topology>\n          <Geometry GeometryType=\"XYZ\">\n";
      item(file, n + " 3", "Float", 8, "/balls/position");
      x += "          </Geometry>\n";
      attribute(file, "radius", false, false, n, "Float", 8, "/balls/radius");
      attribute(file, "velocity", true, false, n, "Float", 8, "/balls/velocity");
      attribute(file, "displacement", true, false, n, "Float", 8, "/balls/displacement");
      attribute(file, "id", false, false, n, "UInt", 8, "/balls/id");
      attribute(file, "groups", false, false, n, "UInt", 8, "/balls/groups");
      x += "        </Grid>\n";
    }
    if (f.triangles > 0) {
      const std::string nt = std::to_string(f.triangles), nv = std::to_string(f.wall_vertices);
      x += "        <Grid Name=\"walls\" GridType=\"Uniform\">\n";
      x += "          <Topology TopologyType=\"Triangle\" NumberOfElements=\"" + nt + "\">\n";
      item(file, nt + " 3", "Int", 8, "/walls/connectivity");
      x += "          </Topology>\n          <Geometry GeometryType=\"XYZ\">\n";
      item(file, nv + " 3", "Float", 8, "/walls/vertices");
      x += "          </Geometry>\n";
      attribute(file, "wall_id", false, true, nt, "UInt", 4, "/walls/wall_id");
      x += "        </Grid>\n";
    }
    if (f.contacts > 0) {
      const std::string nc = std::to_string(f.contacts), np = std::to_string(2 * f.contacts);
      x += "        <Grid Name=\"contacts\" GridType=\"Uniform\">\n";
      x += "          <Topology TopologyType=\"Polyline\" NumberOfElements=\"" + nc +
           "\" NodesPerElement=\"2\">\n";
      item(file, nc + " 2", "Int", 8, "/contacts/connectivity");
      x += "          </Topology>\n          <Geometry GeometryType=\"XYZ\">\n";
      item(file, np + " 3", "Float", 8, "/contacts/points");
      x += "          </Geometry>\n";
      attribute(file, "force", true, true, nc, "Float", 8, "/contacts/force");
      attribute(file, "normal_force", false, true, nc, "Float", 8, "/contacts/normal_force");
      attribute(file, "model", false, true, nc, "Int", 4, "/contacts/model");
      x += "        </Grid>\n";
    }
    if (f.cracks > 0) {
      const std::string nt = std::to_string(f.cracks * kCrackSegments),
                        nv = std::to_string(f.cracks * (kCrackSegments + 1));
      x += "        <Grid Name=\"cracks\" GridType=\"Uniform\">\n";
      x += "          <Topology TopologyType=\"Triangle\" NumberOfElements=\"" + nt + "\">\n";
      item(file, nt + " 3", "Int", 8, "/cracks/connectivity");
      x += "          </Topology>\n          <Geometry GeometryType=\"XYZ\">\n";
      item(file, nv + " 3", "Float", 8, "/cracks/vertices");
      x += "          </Geometry>\n";
      attribute(file, "mode", false, true, nt, "Int", 4, "/cracks/mode");
      attribute(file, "time", false, true, nt, "Float", 8, "/cracks/time");
      attribute(file, "index", false, true, nt, "UInt", 8, "/cracks/index");
      x += "        </Grid>\n";
    }
    x += "      </Grid>\n";
  }
  x += "    </Grid>\n  </Domain>\n</Xdmf>\n";
  return x;
}

}  // namespace talus
