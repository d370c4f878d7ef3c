#pragma once
// ParaView output: one HDF5 file per snapshot and an XDMF 3 index over all of them.
//
// Each write() adds `<dir>/<basename>_<NNNNN>.h5` (NNNNN counts from 00000) holding
//   /balls     position (N x 3), radius, velocity (N x 3), displacement (N x 3), id,
//              groups (membership mask), connectivity (0..N-1, for the Polyvertex cells)
//   /walls     vertices (M x 3), connectivity (K x 3 triangles), wall_id (K)
//   /contacts  points (2C x 3: piece 1 then piece 2 of each contact; a ball centre, and
//              a ball centre or the contact point for a facet), connectivity (C x 2),
//              force (C x 3, on piece 2), normal_force (C, magnitude), model (C, index)
//   /cracks    every crack record (Model::cracks) as a flat disc of radius `size` centred
//              at `pos` in the plane normal to `normal`: a fan of kCrackSegments
//              triangles around the centre. vertices (13K x 3: per crack the centre, then
//              the rim), connectivity (12K x 3), and per triangle mode (1 tension,
//              2 shear), time (when it broke) and index (the crack's index in
//              Model::cracks)
// and rewrites `<dir>/<basename>.xdmf`: a temporal collection with one spatial collection
// per snapshot (Time = model time) of the grids "balls" (Polyvertex), "walls" (Triangle),
// "contacts" (Polyline, 2 nodes per element) and "cracks" (Triangle). A grid with nothing
// in it is left out of its snapshot (its group in the HDF5 file is then empty). Both files are written atomically, so ParaView may read while a run goes.
#include <cstddef>
#include <string>
#include <vector>

namespace talus {

class Model;

// Triangles per crack disc.
inline constexpr std::size_t kCrackSegments = 12;

class SnapshotWriter {
 public:
  // The directory is created on the first write if missing.
  SnapshotWriter(std::string dir, std::string basename);
  // Writes one snapshot and the updated index. Throws talus::Error naming the file.
  void write(const Model& model);

  std::size_t count() const { return frames_.size(); }
  std::string xdmf_path() const;
  // Path of snapshot k (0-based).
  std::string h5_path(std::size_t k) const;

 private:
  struct Frame {
    std::string file;  // name relative to the directory
    double time;
    std::size_t balls, wall_vertices, triangles, contacts, cracks;
  };
  std::string h5_name(std::size_t k) const;
  std::string xdmf_text() const;
  std::string dir_, base_;
  std::vector<Frame> frames_;
};

}  // namespace talus
