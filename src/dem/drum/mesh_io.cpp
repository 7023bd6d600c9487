#include "sagmill/dem/drum/mesh_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numeric>
#include <system_error>
#include <tuple>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/IOStream.hpp>
#include <assimp/IOSystem.hpp>
#include <assimp/Importer.hpp>

#include "sagmill/dem/drum/mesh_precheck.hpp"

#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/config.hpp"
#include "sagmill/io/csv.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/io/vtk_writer.hpp"

namespace sagmill::dem {

namespace fs = std::filesystem;

MeshImportOptions MeshImportOptions::from_config(const io::ConfigSection& mesh) {
  MeshImportOptions o;
  o.scale = mesh.get_double("scale", o.scale, io::Range::positive());
  o.axis = mesh.get_string("axis", o.axis, {"x", "y", "z"});
  const auto t = mesh.get_double_array("translate_m", {0.0, 0.0, 0.0});
  if (t.size() != 3) {
    throw InputError(mesh.where("translate_m") + ": needs 3 numbers (x, y, z in m), got " +
                     std::to_string(t.size()));
  }
  o.translate_m = {t[0], t[1], t[2]};
  o.recentre = mesh.get_bool("recentre", o.recentre);
  o.orientation = mesh.get_string("orientation", o.orientation, {"inward", "keep", "flip"});
  o.limits.require_closed = mesh.get_bool("expect_closed", o.limits.require_closed);
  o.limits.max_triangles = static_cast<std::size_t>(
      mesh.get_int("max_triangles", static_cast<std::int64_t>(o.limits.max_triangles), 1,
                   static_cast<std::int64_t>(MeshLimits::kMaxTrianglesCeiling)));
  return o;
}

namespace {

Vec3 map_axis(const Vec3& p, const std::string& axis) {
  if (axis == "x") return {p.y, p.z, p.x};  // file x → z (cyclic: a proper rotation)
  if (axis == "y") return {p.z, p.x, p.y};  // file y → z
  return p;
}

bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Merges vertices with bit-identical positions; keeps first-occurrence order.
TriangleMesh weld(const std::vector<Vec3>& verts, std::vector<TriangleMesh::Triangle> tris,
                  std::string_view source) {
  std::vector<std::uint32_t> order(verts.size());
  std::iota(order.begin(), order.end(), 0u);
  auto key = [&](std::uint32_t i) {
    return std::make_tuple(verts[i].x, verts[i].y, verts[i].z, i);
  };
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });
  std::vector<std::uint32_t> rep(verts.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::uint32_t i = order[k];
    const bool same = k > 0 && verts[order[k - 1]] == verts[i];
    rep[i] = same ? rep[order[k - 1]] : i;
  }
  std::vector<std::uint32_t> new_id(verts.size(), ~0u);
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < verts.size(); ++i) {
    if (rep[i] != i) continue;
    new_id[i] = static_cast<std::uint32_t>(out.size());
    out.push_back(verts[i]);
  }
  for (auto& t : tris) {
    for (auto& v : t)
      v = new_id[rep[v]];
  }
  return TriangleMesh(std::move(out), std::move(tris), source);
}

void orient(TriangleMesh& mesh, const std::string& orientation) {
  if (orientation == "flip") {
    mesh = flipped(mesh);
  } else if (orientation == "inward") {
    const bool closed = mesh.is_closed() && mesh.is_consistently_oriented();
    const bool outward = closed ? mesh.signed_volume() > 0.0 : axis_facing_score(mesh) < 0.0;
    if (outward) mesh = flipped(mesh);
  }
}

}  // namespace

TriangleMesh place_mesh(const TriangleMesh& raw, const MeshImportOptions& o) {
  std::vector<Vec3> v;
  v.reserve(raw.num_vertices());
  bool all_finite = true;
  for (const Vec3& p : raw.vertices()) {
    v.push_back(map_axis(p * o.scale, o.axis));
    all_finite = all_finite && finite(v.back());
  }
  if (o.recentre && all_finite && !v.empty()) {
    Aabb b;
    for (const Vec3& p : v)
      b.expand(p);
    const Vec3 shift{-0.5 * (b.min.x + b.max.x), -0.5 * (b.min.y + b.max.y), -b.min.z};
    for (Vec3& p : v)
      p += shift;
  }
  for (Vec3& p : v)
    p += o.translate_m;
  if (!all_finite) return TriangleMesh(std::move(v), raw.triangles());  // validate reports it
  return weld(v, raw.triangles(), "mesh");
}

namespace {

// Refuses every file but the buffer assimp is reading: an OBJ's `mtllib` (or any reader's
// reference to another file) must not open files on the user's disk, nor block on a FIFO.
class NoOtherFiles : public Assimp::IOSystem {
 public:
  bool Exists(const char*) const override { return false; }
  char getOsSeparator() const override { return '/'; }
  Assimp::IOStream* Open(const char*, const char*) override { return nullptr; }
  void Close(Assimp::IOStream*) override {}
};

// assimp's meshes as one triangle list (points and lines dropped); refused as soon as it
// is over the limit.
TriangleMesh triangles_of(const aiScene& scene, const MeshLimits& limits, const std::string& src) {
  std::vector<Vec3> verts;
  std::vector<TriangleMesh::Triangle> tris;
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh* mesh = scene.mMeshes[m];
    const auto base = static_cast<std::uint32_t>(verts.size());
    for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
      const aiVector3D& p = mesh->mVertices[i];
      verts.push_back(
          {static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(p.z)});
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines are not surfaces
      tris.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
    if (tris.size() > limits.max_triangles) {
      throw InputError(src + ": the mesh has at least " + std::to_string(tris.size()) +
                       " triangles, more than the limit of " +
                       std::to_string(limits.max_triangles) + " ([drum.mesh] max_triangles; " +
                       "raise it, up to " + std::to_string(MeshLimits::kMaxTrianglesCeiling) +
                       ", to accept a larger mesh)");
    }
  }
  return TriangleMesh(std::move(verts), std::move(tris), src);
}

}  // namespace

TriangleMesh import_mesh_from_memory(std::string_view bytes, std::string_view format,
                                     const MeshImportOptions& o, std::string_view source) {
  const std::string src(source);
  const MeshInputFormat f = mesh_input_format(format, src);
  (void)precheck_mesh_input(bytes, f, o, src);

  Assimp::Importer importer;
  importer.SetIOHandler(new NoOtherFiles);  // the importer owns it
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS,
                              aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                  aiComponent_COLORS | aiComponent_TEXCOORDS |
                                  aiComponent_BONEWEIGHTS | aiComponent_ANIMATIONS |
                                  aiComponent_TEXTURES | aiComponent_LIGHTS | aiComponent_CAMERAS);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // ValidateDataStructure runs first (before the other steps): a face index out of range
  // (which the PLY reader passes on) is refused before Triangulate and JoinIdenticalVertices
  // would read past the vertices.
  const aiScene* scene = importer.ReadFileFromMemory(
      bytes.data(), bytes.size(),
      aiProcess_ValidateDataStructure | aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
          aiProcess_RemoveComponent | aiProcess_SortByPType | aiProcess_PreTransformVertices,
      mesh_format_extension(f));
  if (!scene) {
    throw InputError(src + ": cannot read as a mesh (assimp: " + importer.GetErrorString() + ")");
  }
  TriangleMesh placed = place_mesh(triangles_of(*scene, o.limits, src), o);
  validate_mesh(placed, o.limits, src);
  orient(placed, o.orientation);
  return placed;
}

TriangleMesh import_mesh(const fs::path& file, const MeshImportOptions& o) {
  const std::string src = file.string();
  std::error_code ec;
  if (!fs::exists(file, ec)) throw InputError(src + ": mesh file does not exist");
  if (fs::is_directory(file, ec)) throw InputError(src + ": is a directory, not a mesh file");
  if (!fs::is_regular_file(file, ec)) throw InputError(src + ": not a regular file");
  const std::uintmax_t bytes = fs::file_size(file, ec);
  if (ec) throw InputError(src + ": cannot read the file size: " + ec.message());
  const MeshInputFormat format = mesh_input_format(file.extension().string(), src);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(src + ": cannot open the mesh file");
  // One pass in constant memory before the file is held in memory and parsed: a file over
  // the limits costs the time to read it, not the mesh it claims.
  (void)precheck_mesh_input(in, bytes, format, o, src);
  std::string content(static_cast<std::size_t>(bytes), '\0');
  in.clear();
  in.seekg(0);
  in.read(content.data(), static_cast<std::streamsize>(bytes));
  if (static_cast<std::uintmax_t>(in.gcount()) != bytes || in.peek() != EOF) {
    throw InputError(src + ": the file changed while it was read (its size is no longer " +
                     std::to_string(bytes) + " bytes)");
  }
  // The checked bytes are the parsed bytes: the same checks run again on them (cheap).
  return import_mesh_from_memory(content, mesh_format_extension(format), o, src);
}

namespace {

void put_u32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i)
    s.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}
void put_f32(std::string& s, double v) {
  const float f = static_cast<float>(v);
  std::uint32_t bits = 0;
  std::memcpy(&bits, &f, sizeof bits);
  put_u32(s, bits);
}

std::string one_line(std::string_view text) {
  std::string s(text);
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  return s;
}

}  // namespace

std::string mesh_file_content(const TriangleMesh& mesh, MeshFileFormat format,
                              std::string_view comment) {
  std::string s;
  const std::string note = one_line(comment);
  if (format == MeshFileFormat::stl_binary) {
    std::string header = note.substr(0, 80);
    // A binary header must not start with "solid" (readers would take it for ASCII).
    if (header.rfind("solid", 0) == 0) header[0] = 'S';
    header.resize(80, ' ');
    s = header;
    put_u32(s, static_cast<std::uint32_t>(mesh.num_triangles()));
    for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
      const Vec3& n = mesh.normal(t);
      put_f32(s, n.x);
      put_f32(s, n.y);
      put_f32(s, n.z);
      for (const Vec3& p : mesh.corners(t)) {
        put_f32(s, p.x);
        put_f32(s, p.y);
        put_f32(s, p.z);
      }
      s.push_back('\0');
      s.push_back('\0');
    }
    return s;
  }
  auto f = [](double v) { return io::format_double(v); };
  if (format == MeshFileFormat::stl_ascii) {
    const std::string name = note.empty() ? "sagmill" : note;
    s += "solid " + name + "\n";
    for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
      const Vec3& n = mesh.normal(t);
      s += "  facet normal " + f(n.x) + ' ' + f(n.y) + ' ' + f(n.z) + "\n    outer loop\n";
      for (const Vec3& p : mesh.corners(t)) {
        s += "      vertex " + f(p.x) + ' ' + f(p.y) + ' ' + f(p.z) + '\n';
      }
      s += "    endloop\n  endfacet\n";
    }
    s += "endsolid " + name + "\n";
    return s;
  }
  if (format == MeshFileFormat::vtk) {
    io::VtkPolyData vtk;
    vtk.title = note.empty() ? std::string("sagmill mesh") : std::string(note);
    for (const Vec3& p : mesh.vertices())
      vtk.points.push_back({p.x, p.y, p.z});
    for (const auto& t : mesh.triangles()) {
      vtk.triangles.push_back(
          {static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2])});
    }
    return s + io::vtk_polydata_text(vtk);
  }
  if (!note.empty()) s += (note[0] == '#' ? "" : "# ") + note + '\n';
  for (const Vec3& p : mesh.vertices())
    s += "v " + f(p.x) + ' ' + f(p.y) + ' ' + f(p.z) + '\n';
  for (const auto& t : mesh.triangles()) {
    s += "f " + std::to_string(t[0] + 1) + ' ' + std::to_string(t[1] + 1) + ' ' +
         std::to_string(t[2] + 1) + '\n';
  }
  return s;
}

TriangleMesh rotated_about_z(const TriangleMesh& mesh, double theta) {
  const double c = std::cos(theta), sn = std::sin(theta);
  std::vector<Vec3> v;
  v.reserve(mesh.num_vertices());
  for (const Vec3& p : mesh.vertices())
    v.push_back({c * p.x - sn * p.y, sn * p.x + c * p.y, p.z});
  return TriangleMesh(std::move(v), mesh.triangles());
}

void write_mesh(const fs::path& path, const TriangleMesh& mesh, MeshFileFormat format,
                std::string_view comment) {
  io::write_file_atomically(path, mesh_file_content(mesh, format, comment));
}

}  // namespace sagmill::dem
