#pragma once
// Legacy-format VTK POLYDATA files (ParaView, VisIt): particles as points with
// per-point scalars and vectors, meshes as triangles. ASCII, so files diff and survive
// any endianness; written atomically.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace sagmill::io {

struct VtkPolyData {
  std::string title = "sagmill";  ///< first line; provenance goes here (one line, < 256 chars)
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<int, 3>> triangles;  ///< indices into points; empty for particles
  struct Scalars {
    std::string name;
    std::vector<double> values;  ///< one per point
  };
  struct Vectors {
    std::string name;
    std::vector<std::array<double, 3>> values;  ///< one per point
  };
  std::vector<Scalars> point_scalars;
  std::vector<Vectors> point_vectors;
};

/// The file text; std::invalid_argument when an array's length differs from the point
/// count or a triangle index is out of range.
std::string vtk_polydata_text(const VtkPolyData& data);

void write_vtk_polydata(const std::filesystem::path& path, const VtkPolyData& data);

}  // namespace sagmill::io
