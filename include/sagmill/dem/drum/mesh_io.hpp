#pragma once
// Reading drum / liner meshes through assimp (STL, OBJ, PLY and the other formats assimp
// knows) and writing meshes as STL (binary or ASCII) and OBJ for inspection.
//
// Import: p_drum = A · (scale · p_file) + translate, where A maps the file's drum axis to z
// by a cyclic permutation of the axes (a proper rotation): axis "x" → (y, z, x),
// "y" → (z, x, y), "z" → identity. With recentre, the box centre is then moved onto the
// z axis and the lowest z to 0 (before translate). Identical positions are welded, the
// orientation is fixed if asked, and the result is validated (validate_mesh) with every
// error naming the file.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "sagmill/dem/drum/triangle_mesh.hpp"
#include "sagmill/dem/vec3.hpp"

namespace sagmill::io {
class ConfigSection;
}

namespace sagmill::dem {

struct MeshImportOptions {
  double scale = 1.0;      ///< file units → metres (0.001 for mm)
  std::string axis = "z";  ///< the file's drum axis: "x", "y" or "z"
  Vec3 translate_m;        ///< applied last, in metres
  bool recentre = false;
  /// "inward": make normals face the drum interior (closed: negative signed volume; open:
  /// facing the axis); "keep": as in the file; "flip": reversed.
  std::string orientation = "inward";
  MeshLimits limits;
  std::uintmax_t max_file_bytes = std::uintmax_t{2} << 30;

  /// Reads [drum.mesh]: scale, axis, translate_m (3 numbers), recentre, orientation,
  /// expect_closed (→ limits.require_closed), max_triangles.
  static MeshImportOptions from_config(const io::ConfigSection& mesh);
};

/// Imports and validates a mesh file; InputError naming the file for a missing, empty,
/// unreadable or invalid mesh.
TriangleMesh import_mesh(const std::filesystem::path& file, const MeshImportOptions& options = {});

/// The placement of import_mesh without validation (vertices mapped, welded by position).
TriangleMesh place_mesh(const TriangleMesh& raw, const MeshImportOptions& options);

/// stl_binary, stl_ascii and obj are read back by import_mesh; vtk is the legacy ASCII
/// POLYDATA format for ParaView (written only).
enum class MeshFileFormat { stl_binary, stl_ascii, obj, vtk };

/// The mesh as file content. `comment` (e.g. io::provenance_comment) goes into the binary
/// STL header (first 80 bytes), the ASCII STL solid name line, an OBJ '#' line or the VTK
/// title line.
std::string mesh_file_content(const TriangleMesh& mesh, MeshFileFormat format,
                              std::string_view comment = "");
/// A copy of the mesh turned by θ about the z axis (e.g. the drum frame → world at time t,
/// for output).
TriangleMesh rotated_about_z(const TriangleMesh& mesh, double theta);

/// Writes atomically (io::write_file_atomically).
void write_mesh(const std::filesystem::path& path, const TriangleMesh& mesh, MeshFileFormat format,
                std::string_view comment = "");

}  // namespace sagmill::dem
