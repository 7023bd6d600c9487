// libFuzzer target: mesh bytes through dem::import_mesh_from_memory — the pre-read check
// (precheck_mesh_input), assimp from memory, placement and validate_mesh — as import_mesh
// does for a file. The first byte picks the format hint (stl, obj, ply) and the options
// (closed or open, orientation); the rest is the file. Bad input must end as a
// sagmill::InputError; anything else is a finding. tests/fuzz/README.md.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "sagmill/dem/drum/mesh_io.hpp"
#include "sagmill/io/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const kFormats[] = {"stl", "obj", "ply"};
  static const char* const kOrientations[] = {"inward", "keep", "flip", "inward"};
  const std::uint8_t pick = data[0];
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  sagmill::dem::MeshImportOptions o;
  // Small limits keep a run fast; the limits' own arithmetic is the same at any size.
  o.limits.max_triangles = 20'000;
  o.limits.require_closed = (pick & 0x4u) != 0;
  o.orientation = kOrientations[(pick >> 3) & 0x3u];
  o.recentre = (pick & 0x20u) != 0;
  try {
    (void)sagmill::dem::import_mesh_from_memory(bytes, kFormats[(pick & 0x3u) % 3], o, "fuzz");
  } catch (const sagmill::InputError&) {
  }
  return 0;
}
