#pragma once
// Reading drum / liner meshes through assimp (STL, OBJ and PLY: mesh_precheck.hpp says why
// only these) and writing meshes as STL (binary or ASCII) and OBJ for inspection.
//
// A file or a buffer is first checked by precheck_mesh_input (its size, and the triangles
// and vertices its header or a cheap pass bound), then read by assimp from memory with no
// access to other files (an OBJ's mtllib is not opened), then placed and validated.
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
  /// The most bytes any mesh file may have (not a config key): 3 GiB holds a binary STL of
  /// the largest max_triangles (84 + 50 × 5e7 bytes) and stays below assimp 5.2's 32-bit
  /// file sizes.
  std::uintmax_t max_file_bytes = std::uintmax_t{3} << 30;

  /// Reads [drum.mesh]: scale, axis, translate_m (3 numbers), recentre, orientation,
  /// expect_closed (→ limits.require_closed), max_triangles.
  static MeshImportOptions from_config(const io::ConfigSection& mesh);
};

/// Imports and validates a mesh file (.stl, .obj or .ply, by its extension); InputError
/// naming the file for a missing, empty, unreadable, too large or invalid mesh. The file is
/// checked by a pass over it (precheck_mesh_input) before it is read into memory, then
/// imported as import_mesh_from_memory does.
TriangleMesh import_mesh(const std::filesystem::path& file, const MeshImportOptions& options = {});

/// Imports and validates a mesh held in memory: `format` is "stl", "obj" or "ply" (any case,
/// a leading dot allowed); `source` names it in messages. The path import_mesh takes.
TriangleMesh import_mesh_from_memory(std::string_view bytes, std::string_view format,
                                     const MeshImportOptions& options = {},
                                     std::string_view source = "mesh");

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
