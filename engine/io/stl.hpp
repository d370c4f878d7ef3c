#pragma once
// STL import/export for walls. Triangles are welded into a shared-vertex mesh on load,
// because ball-facet contact detection relies on the edge and vertex topology.
#include <string>

#include "core/wall.hpp"

namespace talus {

// Reads an ASCII or binary STL file (binary when its size is 84 + 50 * triangle count).
// Vertices closer than weld_tolerance are merged (a negative tolerance means 1e-9 times
// the bounding-box diagonal); zero-area triangles are dropped. Throws talus::Error naming
// the file on a missing, truncated or malformed file.
Wall load_stl(const std::string& name, const std::string& path, double weld_tolerance = -1);

// Write the wall's facets (written to path + ".tmp", then renamed into place, so readers
// never see a half-written file). Binary STL stores single-precision coordinates.
void save_stl_ascii(const Wall& wall, const std::string& path);
void save_stl_binary(const Wall& wall, const std::string& path);

}  // namespace talus
