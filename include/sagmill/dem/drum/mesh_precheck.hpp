#pragma once
// The check of a mesh file's bytes before assimp reads them: one pass over the bytes, in
// constant memory, that bounds how many triangles and vertices assimp would build, and
// refuses the file when the bound is over the limits — so that a huge or hostile file is
// refused at the cost of reading it, never at the cost of the mesh it claims to hold.
//
// Only STL, OBJ and PLY are accepted: their triangle counts can be bounded this way (the
// binary STL header, the PLY header and body, the OBJ face lines, the ASCII STL facets).
// Other formats assimp knows are refused: their size says little about what they
// unpack to (compressed containers) and their readers are a larger attack surface.
// docs/security.md lists the rules and why each is there.
#include <cstdint>
#include <istream>
#include <string>
#include <string_view>

#include "sagmill/dem/drum/mesh_io.hpp"

namespace sagmill::dem {

enum class MeshInputFormat { stl, obj, ply };

/// "stl", "obj" or "ply" in any case, with or without a leading dot (a file's extension or
/// a format hint); InputError naming `source` for anything else.
MeshInputFormat mesh_input_format(std::string_view hint, std::string_view source);
/// "stl", "obj", "ply": the hint assimp is given.
const char* mesh_format_extension(MeshInputFormat format);

/// A text mesh file (ASCII STL, OBJ, ASCII PLY; binary PLY too) may have at most
/// kMeshFileFixedBytes + kMeshFileBytesPerTriangle × max_triangles bytes: generous for
/// any real file (ASCII STL written with 17 digits takes about 340 bytes per triangle) and
/// proportional to the triangle limit, so that assimp's copy of the file is too. A binary
/// STL must be exactly 84 + 50 × its header's count.
inline constexpr std::uint64_t kMeshFileBytesPerTriangle = 1024;
inline constexpr std::uint64_t kMeshFileFixedBytes = std::uint64_t{1} << 20;
/// A vertex count above this × max_triangles is refused (a triangle soup has 3).
inline constexpr std::uint64_t kMeshVerticesPerTriangle = 3;
/// At most this many ASCII STL solids, or OBJ lines that may start a new object or mesh
/// (`o`, `g`, `usemtl`, `mtllib`): assimp makes a mesh and a node of about 1 KiB each for
/// every one, which a file of 12-byte lines could otherwise multiply.
inline constexpr std::uint64_t kMeshMaxParts = 100'000;
/// An OBJ line longer than this is refused (it is buffered to count its face's vertices).
inline constexpr std::size_t kObjMaxLineBytes = std::size_t{1} << 20;

/// What the check found: upper bounds of what assimp will build from the bytes.
struct MeshInputSurvey {
  MeshInputFormat format = MeshInputFormat::stl;
  std::string flavour;  ///< "binary STL", "ASCII STL", "OBJ", "ASCII PLY", "binary PLY"
  std::uint64_t bytes = 0;
  std::uint64_t triangles = 0;  ///< at most this many triangles after triangulation
  std::uint64_t vertices = 0;   ///< at most this many vertices (ASCII STL: 3 × triangles)
};

/// Reads `bytes` bytes from `in` once, front to back, building nothing, and throws an
/// InputError naming `source`, what was found and the limit (with `[drum.mesh]
/// max_triangles` where raising it helps) when the file is empty, over
/// options.max_file_bytes or the text-size limit, claims more triangles or vertices than
/// the limits allow, is not the format it says (a binary STL whose header count disagrees
/// with its size), or has a shape assimp 5.2 mishandles (docs/security.md). Short reads
/// (the file changed under us) are refused too.
MeshInputSurvey precheck_mesh_input(std::istream& in, std::uint64_t bytes, MeshInputFormat format,
                                    const MeshImportOptions& options, std::string_view source);

/// The same on bytes in memory.
MeshInputSurvey precheck_mesh_input(std::string_view bytes, MeshInputFormat format,
                                    const MeshImportOptions& options, std::string_view source);

}  // namespace sagmill::dem
