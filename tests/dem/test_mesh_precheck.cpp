// The limits of a mesh file applied before assimp reads it (issue 18, defect 4): a header
// or a cheap pass over the bytes bounds the triangles, in constant memory; the file path
// and the memory path give the same mesh.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "mesh_test_util.hpp"
#include "sagmill/dem/drum/drum_mesh.hpp"
#include "sagmill/dem/drum/mesh_io.hpp"
#include "sagmill/dem/drum/mesh_precheck.hpp"
#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/error.hpp"
#include "test_support.hpp"

namespace sagmill::dem {
namespace {

namespace fs = std::filesystem;

std::string import_error(const fs::path& file, const MeshImportOptions& o = {}) {
  try {
    import_mesh(file, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string memory_error(const std::string& bytes, const std::string& format,
                         const MeshImportOptions& o = {}) {
  try {
    import_mesh_from_memory(bytes, format, o, "buffer");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

void expect_has(const std::string& msg, const std::string& what) {
  EXPECT_NE(msg.find(what), std::string::npos) << "expected '" << what << "' in: " << msg;
}

std::string binary_stl_header(std::uint32_t count, const std::string& text = "binary") {
  std::string h = text;
  h.resize(80, ' ');
  for (int i = 0; i < 4; ++i)
    h.push_back(static_cast<char>((count >> (8 * i)) & 0xffu));
  return h;
}

long max_rss_kib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

const char* kTetObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 4 2\nf 1 3 4\nf 2 4 3\n";

TEST(MeshPrecheck, ASparseBinaryStlClaimingTenMillionTrianglesIsRefusedBeforeTheRead) {
  sagmill::test::TempDir dir;
  const fs::path file = dir / "huge.stl";
  io::write_file_atomically(file, binary_stl_header(10'000'000));
  // A hole up to the size the header claims: 500 MB on paper, one block on disk.
  const std::uint64_t size = 84 + 50ull * 10'000'000;
  ASSERT_EQ(truncate(file.c_str(), static_cast<off_t>(size)), 0);
  ASSERT_EQ(fs::file_size(file), size);
  const long before = max_rss_kib();
  const std::string msg = import_error(file);
  expect_has(msg, file.string());
  expect_has(msg, "the binary STL header says 10000000 triangles");
  expect_has(msg, "more than the limit of 5000000");
  expect_has(msg, "[drum.mesh] max_triangles");
  expect_has(msg, "up to 50000000");
  // Refused from its header: nothing like the 500 MB file (or the mesh) was held.
  EXPECT_LT(max_rss_kib() - before, 64 * 1024);
  // Raised to allow it, the size rule still holds the count to the file.
  MeshImportOptions o;
  o.limits.max_triangles = 9'999'999;
  expect_has(import_error(file, o), "more than the limit of 9999999");
}

TEST(MeshPrecheck, ABinaryStlHeaderCountThatDisagreesWithTheFileSizeIsRefused) {
  const std::string tet = mesh_file_content(tm::tetrahedron(), MeshFileFormat::stl_binary);
  ASSERT_EQ(tet.size(), 84u + 4 * 50);
  std::string five = tet;
  five[80] = 5;
  const std::string msg = memory_error(five, "stl");
  expect_has(msg, "buffer: not an STL file: as a binary STL, its header says 5 triangles");
  expect_has(msg, "84 + 50 × 5 = 334 bytes, but the file has 284 bytes");
  // A count whose 84 + 50·n wraps to the file size in 32 bits (assimp 5.2 takes it for a
  // binary STL) is refused naming the real size.
  std::string wrapped = tet;
  const std::uint32_t n = 0x80000004u;
  for (int i = 0; i < 4; ++i)
    wrapped[80 + i] = static_cast<char>((n >> (8 * i)) & 0xffu);
  expect_has(memory_error(wrapped, "stl"),
             "header says 2147483652 triangles, which take 84 + 50 × 2147483652 = "
             "107374182684 bytes, but the file has 284 bytes");
  // A binary header that starts with "solid" (some exporters write one) and a wrong count:
  // no ASCII facets either, and the message says both.
  std::string solid = binary_stl_header(7, "solid part") + tet.substr(84);
  expect_has(memory_error(solid, "stl"),
             "; as a binary STL (whose header may start with 'solid' too) its header says 7");
  expect_has(memory_error(solid, "stl"),
             "says 7 triangles, which take 434 bytes, but the file has 284");
  expect_has(memory_error(binary_stl_header(0), "stl"), "the binary STL header says 0 triangles");
  expect_has(memory_error("solid", "stl"), "too short for a binary STL");
}

TEST(MeshPrecheck, AnObjOrAsciiStlOverASmallLimitIsRefusedFromItsLines) {
  sagmill::test::TempDir dir;
  const TriangleMesh drum = generate_drum_mesh(tm::small_drum());
  ASSERT_GT(drum.num_triangles(), 300u);
  MeshImportOptions small;
  small.limits.max_triangles = 300;
  write_mesh(dir / "d.obj", drum, MeshFileFormat::obj);
  const std::string obj = import_error(dir / "d.obj", small);
  expect_has(obj, (dir / "d.obj").string());
  expect_has(obj, "make 301 triangles, more than the limit of 300 ([drum.mesh] max_triangles");
  write_mesh(dir / "a.stl", drum, MeshFileFormat::stl_ascii);
  const std::string stl = import_error(dir / "a.stl", small);
  expect_has(stl, (dir / "a.stl").string());
  expect_has(stl, "301 triangles, more than the limit of 300 ([drum.mesh] max_triangles");
  // Within the limit, both import.
  MeshImportOptions enough;
  enough.limits.max_triangles = drum.num_triangles();
  EXPECT_EQ(import_mesh(dir / "d.obj", enough).num_triangles(), drum.num_triangles());
  EXPECT_EQ(import_mesh(dir / "a.stl", enough).num_triangles(), drum.num_triangles());
  // The text-size rule: 1 MiB + 1 KiB per allowed triangle.
  MeshImportOptions one;
  one.limits.max_triangles = 1;
  expect_has(
      memory_error(std::string(kTetObj) + "#" + std::string(2 << 20, 'x') + "\n", "obj", one),
      "more than the 1049600 allowed for 1 triangles (1 MiB + 1 KiB per triangle)");
}

TEST(MeshPrecheck, AnObjPolygonCountsItsTrianglesAsAssimpMakesThem) {
  // A hexagon is four triangles once triangulated.
  const std::string hexagon =
      "v 1 0 0\nv 0.5 0.8 0\nv -0.5 0.8 0\nv -1 0 0\nv -0.5 -0.8 0\nv 0.5 -0.8 0\n"
      "f 1 2 3 4 5 6\n";
  MeshImportOptions o;
  o.limits.require_closed = false;
  o.orientation = "keep";
  EXPECT_EQ(precheck_mesh_input(hexagon, MeshInputFormat::obj, o, "hex").triangles, 4u);
  EXPECT_EQ(import_mesh_from_memory(hexagon, "obj", o).num_triangles(), 4u);
  o.limits.max_triangles = 3;
  expect_has(memory_error(hexagon, "obj", o), "make 4 triangles, more than the limit of 3");
  // assimp's face parser steps by the digits of each value: "0001" is four vertices.
  EXPECT_EQ(
      precheck_mesh_input("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0001 2 3\n", MeshInputFormat::obj, {}, "q")
          .triangles,
      4u);
  EXPECT_EQ(precheck_mesh_input("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1/1 2/2/2 3/3/3\n",
                                MeshInputFormat::obj, {}, "q")
                .triangles,
            1u);
  // Vertices beyond 3 per allowed triangle.
  o.limits.max_triangles = 1;
  expect_has(memory_error(kTetObj, "obj", o), "the OBJ has, by line 4, 4 vertices");
}

TEST(MeshPrecheck, APlyHeaderOverTheLimitIsRefusedBeforeItsBody) {
  const std::string head = "ply\nformat ascii 1.0\ncomment made by hand\n";
  const std::string vertex =
      "element vertex 4\nproperty float x\nproperty float y\n"
      "property float z\n";
  const std::string face = "property list uchar int vertex_indices\nend_header\n";
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 3 1\n3 0 2 3\n3 1 3 2\n";
  const std::string tet = head + vertex + "element face 4\n" + face + body;
  EXPECT_EQ(import_mesh_from_memory(tet, "ply").num_triangles(), 4u);
  // Six million faces claimed by the header (over the default 5 million): refused at once.
  const std::string many = head + vertex + "element face 6000000\n" + face + body;
  const std::string msg = memory_error(many, "ply");
  expect_has(msg, "buffer: the PLY header says 6000000 faces, more than the limit of 5000000");
  expect_has(msg, "[drum.mesh] max_triangles");
  MeshImportOptions small;
  small.limits.max_triangles = 3;
  expect_has(memory_error(tet, "ply", small), "says 4 faces, more than the limit of 3");
  // Vertices, and counts the data cannot hold.
  expect_has(memory_error(head +
                              "element vertex 20000000\nproperty float x\nproperty float y\n"
                              "property float z\nelement face 4\n" +
                              face + body,
                          "ply"),
             "the PLY header says 20000000 vertices, more than the 15000000");
  expect_has(memory_error(head +
                              "element vertex 400\nproperty float x\nproperty float y\n"
                              "property float z\nelement face 4\n" +
                              face + body,
                          "ply"),
             "the PLY header's element counts need at least 400 bytes of data, but the file "
             "has 56 after the header");
  expect_has(memory_error(head + vertex + "element face 4\n" + face + body.substr(0, 40), "ply"),
             "the ASCII PLY ends before element 'face' 2 (the header says 4)");
}

TEST(MeshPrecheck, APlyListLongerThanItsDataIsRefused) {
  // assimp 5.2 allocates a list of the length it reads before reading the list: 3e9
  // indices would be 24 GB.
  const std::string head =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uint int vertex_indices\nend_header\n";
  const std::string ascii = "ply\nformat ascii 1.0\n" + head + "0 0 0\n1 0 0\n0 1 0\n";
  expect_has(memory_error(ascii + "3000000000 0 1 2\n", "ply"),
             "element 'face' 0: a list of 3000000000 values, but the line has 3 more");
  std::string binary = "ply\nformat binary_little_endian 1.0\n" + head;
  binary += std::string(36, '\0');               // three vertices
  binary += std::string("\xff\xff\xff\xff", 4);  // the list length
  binary += std::string(12, '\0');
  expect_has(memory_error(binary, "ply"), "has a list of 4294967295 values, more than the 12");
  // A list length of a signed type that is negative.
  std::string negative = "ply\nformat binary_big_endian 1.0\n" + head;
  const auto at = negative.find("uint int");
  negative.replace(at, 8, "int int");
  negative += std::string(36, '\0') + "\xff\xff\xff\xfd" + std::string(12, '\0');
  expect_has(memory_error(negative, "ply"), "has a list of negative length -3");
  // Found by fuzz_mesh (a leak under AddressSanitizer, seed
  // tests/fuzz/mesh/regress-tristrips-binary-be.ply): assimp 5.2.5 keeps one triangle of a
  // strip of four and leaks the rest, so strips are refused.
  const std::string strip =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement tristrips 1\nproperty list int int vertex_indices\n"
      "end_header\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n4 0 1 2 3\n";
  expect_has(memory_error(strip, "ply"),
             "PLY line 7: triangle strips (element tristrips) are not read");
  // Found by fuzz_mesh (an abort, seed tests/fuzz/mesh/regress-ply-empty-faces.ply): a face
  // of no vertices fails an assertion in assimp 5.2's triangulation, which ends the process.
  std::string empty = "ply\nformat binary_little_endian 1.0\n" + head;
  empty += std::string(36, '\0') + std::string(4, '\0');
  expect_has(memory_error(empty, "ply"),
             "PLY element 'face' 0 has 0 vertex indices; a face needs at least 3");
  expect_has(memory_error(ascii + "2 0 1\n", "ply"),
             "PLY line 13: element 'face' 0 has 2 vertex indices");
  // A vertex index out of range is refused by assimp's ValidateDataStructure, which runs
  // before the steps that would read past the vertices.
  const std::string out_of_range = memory_error(ascii + "3 0 1 9\n", "ply");
  expect_has(out_of_range, "buffer: cannot read as a mesh (assimp: ");
  expect_has(out_of_range, "out of range");
  // A header sagmill does not read fully is refused rather than guessed.
  expect_has(
      memory_error("ply\nformat ascii 1.0\nelement vertex 1\nfrobnicate\nend_header\n", "ply"),
      "PLY line 4: not a header line sagmill reads");
}

TEST(MeshPrecheck, TextShapesAssimpMisreadsAreRefused) {
  expect_has(memory_error(std::string(kTetObj) + "f 1 2\\\n 3\n", "obj"),
             "OBJ line 9 ends with a backslash (a line continuation)");
  expect_has(memory_error("v 0 0 0\rv 1 0 0\r", "obj"), "carriage return not followed");
  expect_has(memory_error(std::string("v 0 0 0\n\0f 1 1 1\n", 17), "obj"), "NUL byte");
  expect_has(memory_error(std::string(kTetObj) + "f 1 x 3\n", "obj"),
             "OBJ line 9: a face index that is 0 or not a number");
  // Found by fuzz_mesh against an instrumented assimp (a leak, seed
  // tests/fuzz/mesh/regress-obj-index-out-of-range.obj): assimp 5.2 throws on a vertex index
  // out of range after it built the meshes before it, and leaks them.
  expect_has(memory_error(std::string(kTetObj) + "o b\nf 1 2 9\n", "obj"),
             "buffer: the OBJ's faces refer to vertex 9, but it has 4 vertices");
  expect_has(memory_error(std::string(kTetObj) + "f 1 2 -5\n", "obj"),
             "OBJ line 9 refers to vertex -5 (counted back), but only 4 vertices come before it");
  expect_has(memory_error(std::string(kTetObj) + "v 1 2\n", "obj"),
             "OBJ line 9: a vertex is 'v x y z'");
  expect_has(memory_error(std::string(kTetObj) + "v .5 1 2\n", "obj"),
             "OBJ line 9: a vertex is 'v x y z'");
  expect_has(memory_error(std::string(kTetObj) + "f 1 2 3000000000\n", "obj"),
             "OBJ line 9: a face index beyond 2^31");
  expect_has(memory_error("  solid x\nfacet normal 0 0 1\n", "stl"), "blanks before 'solid'");
  // Found by fuzz_mesh (a leak under AddressSanitizer, seed
  // tests/fuzz/mesh/regress-stl-facet-of-two-vertices.stl): assimp 5.2 leaks the mesh it
  // builds on every error it throws, so only well-formed ASCII STL reaches it.
  const std::string facet = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n";
  expect_has(memory_error(facet + "vertex 1 0 0\nendloop\nendfacet\nendsolid t\n", "stl"),
             "ASCII STL line 6: expected 'vertex', found 'endloop'");
  expect_has(memory_error(facet + "vertex 1 0 0\n", "stl"), "expected 'vertex', found ''");
  expect_has(memory_error("solid " + std::string(1100, 'n') + "\n", "stl"),
             "a word longer than 1000 bytes");
  expect_has(memory_error(facet + "vertex 1 nan 0\n", "stl"), "'nan' is not a number");
  // Found by fuzz_mesh in CI (a leak under AddressSanitizer, seeds
  // tests/fuzz/mesh/regress-stl-line-end-in-*.stl): assimp 5.2 reads a normal's or a vertex's
  // numbers across blanks but not across a line end, so it drops the normal or throws, and
  // leaks the mesh either way.
  const std::string tail = "endloop\nendfacet\nendsolid t\n";
  const std::string verts = "vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n";
  expect_has(memory_error("solid t\nfacet \nnormal 0 0 1\nouter loop\n" + verts + tail, "stl"),
             "ASCII STL line 3: a line end inside 'facet normal' before 'normal'");
  expect_has(memory_error("solid t\nfacet normal 0 0\n1\nouter loop\n" + verts + tail, "stl"),
             "a line end inside 'facet normal' before '1'");
  expect_has(memory_error(facet + "vertex 1 0\n0\nvertex 0 1 0\n" + tail, "stl"),
             "ASCII STL line 6: a line end inside 'vertex' before '0'");
  expect_has(memory_error(facet + "vertex \r1 0 0\nvertex 0 1 0\n" + tail, "stl"),
             "a line end inside 'vertex' before '1'");
  // Blanks of any kind between them, and CRLF or CR line ends elsewhere, are fine.
  MeshImportOptions open;
  open.limits.require_closed = false;
  EXPECT_EQ(import_mesh_from_memory("solid t\r\nfacet  normal\t0 0 1\r\n outer\r\nloop\r\n"
                                    "vertex 0 0 0\rvertex 1\t\t0 0\nvertex 0 1 0\n" +
                                        tail,
                                    "stl", open)
                .num_triangles(),
            1u);
  // Parts assimp makes a mesh and a node of (about 2 KiB for a 4-byte line) are capped.
  std::string objects;
  for (std::uint64_t i = 0; i <= kMeshMaxParts; ++i)
    objects += "o x\n";
  expect_has(memory_error(objects, "obj"), "the OBJ has more than 100000 o, g, usemtl and mtllib");
  std::string solids;
  for (std::uint64_t i = 0; i <= kMeshMaxParts; ++i)
    solids += "solid x\nendsolid x\n";
  expect_has(memory_error(solids, "stl"), "the ASCII STL has more than 100000 solids");
  // CRLF line ends are fine.
  std::string crlf;
  for (char c : std::string(kTetObj))
    crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  EXPECT_EQ(import_mesh_from_memory(crlf, "obj").num_triangles(), 4u);
}

TEST(MeshPrecheck, OnlyStlObjAndPlyAreRead) {
  sagmill::test::TempDir dir;
  io::write_file_atomically(dir / "drum.dae", "<COLLADA/>");
  expect_has(import_error(dir / "drum.dae"),
             "the mesh format '.dae' is not read: sagmill reads STL (.stl), OBJ (.obj) and PLY");
  expect_has(memory_error(kTetObj, "fbx"), "buffer: the mesh format 'fbx' is not read");
  EXPECT_EQ(mesh_input_format(".STL", "x"), MeshInputFormat::stl);
  EXPECT_EQ(mesh_input_format("Ply", "x"), MeshInputFormat::ply);
  // The extension decides, not the content: an OBJ named .stl is not an STL.
  io::write_file_atomically(dir / "tet.stl", kTetObj);
  expect_has(import_error(dir / "tet.stl"), "not an ASCII STL (which starts with 'solid')");
}

TEST(MeshPrecheck, TheFilePathAndTheMemoryPathGiveTheSameMesh) {
  sagmill::test::TempDir dir;
  const TriangleMesh drum = generate_drum_mesh(tm::small_drum());
  MeshImportOptions o;
  o.scale = 2.0;
  o.axis = "y";
  for (auto [name, format] :
       {std::pair{"d.stl", MeshFileFormat::stl_binary},
        std::pair{"a.stl", MeshFileFormat::stl_ascii}, std::pair{"d.obj", MeshFileFormat::obj}}) {
    SCOPED_TRACE(name);
    write_mesh(dir / name, drum, format);
    const TriangleMesh from_file = import_mesh(dir / name, o);
    const TriangleMesh from_memory = import_mesh_from_memory(
        io::read_file(dir / name), fs::path(name).extension().string(), o, name);
    EXPECT_EQ(from_file.vertices(), from_memory.vertices());
    EXPECT_EQ(from_file.triangles(), from_memory.triangles());
    EXPECT_EQ(from_file.num_triangles(), drum.num_triangles());
    const MeshInputSurvey s =
        precheck_mesh_input(io::read_file(dir / name),
                            mesh_input_format(fs::path(name).extension().string(), name), o, name);
    EXPECT_EQ(s.triangles, drum.num_triangles());  // the bound is exact for our files
  }
}

}  // namespace
}  // namespace sagmill::dem
