#include "sagmill/dem/drum/triangle_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <tuple>

#include "sagmill/io/error.hpp"

namespace sagmill::dem {

namespace {

std::string format_vec(const Vec3& v) {
  std::ostringstream s;
  s.precision(9);
  s << '(' << v.x << ", " << v.y << ", " << v.z << ')';
  return s.str();
}

bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

void Aabb::expand(const Vec3& p) {
  min.x = std::min(min.x, p.x);
  min.y = std::min(min.y, p.y);
  min.z = std::min(min.z, p.z);
  max.x = std::max(max.x, p.x);
  max.y = std::max(max.y, p.y);
  max.z = std::max(max.z, p.z);
}

TriangleMesh::TriangleMesh(std::vector<Vec3> vertices, std::vector<Triangle> triangles,
                           std::string_view source)
    : vertices_(std::move(vertices)), triangles_(std::move(triangles)) {
  const std::size_t nv = vertices_.size();
  if (nv > 0xffffffffu) throw InputError(std::string(source) + ": too many vertices");
  for (std::size_t t = 0; t < triangles_.size(); ++t) {
    for (std::uint32_t v : triangles_[t]) {
      if (v >= nv) {
        throw InputError(std::string(source) + ": triangle " + std::to_string(t) +
                         " references vertex " + std::to_string(v) + " but the mesh has " +
                         std::to_string(nv) + " vertices");
      }
    }
  }
  build();
}

void TriangleMesh::build() {
  const std::size_t nt = triangles_.size();
  const std::size_t nv = vertices_.size();
  normals_.resize(nt);
  areas_.resize(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto c = corners(t);
    const Vec3 n = cross(c[1] - c[0], c[2] - c[0]);
    const double len = norm(n);
    areas_[t] = 0.5 * len;
    normals_[t] = len > 0.0 && std::isfinite(len) ? n / len : Vec3{};
  }
  bounds_ = Aabb{};
  for (const Vec3& v : vertices_)
    bounds_.expand(v);

  // Unique edges: sort (v0, v1, triangle, k) records.
  struct Rec {
    std::uint32_t v0, v1, tri, k;
  };
  std::vector<Rec> recs;
  recs.reserve(3 * nt);
  for (std::size_t t = 0; t < nt; ++t) {
    for (std::uint32_t k = 0; k < 3; ++k) {
      std::uint32_t a = triangles_[t][k];
      std::uint32_t b = triangles_[t][(k + 1) % 3];
      if (a > b) std::swap(a, b);
      recs.push_back({a, b, static_cast<std::uint32_t>(t), k});
    }
  }
  std::sort(recs.begin(), recs.end(), [](const Rec& x, const Rec& y) {
    return std::tie(x.v0, x.v1, x.tri, x.k) < std::tie(y.v0, y.v1, y.tri, y.k);
  });
  edges_.clear();
  triangle_edges_.assign(nt, {0, 0, 0});
  edge_tri_offset_.assign(1, 0);
  edge_tri_.clear();
  edge_tri_.reserve(recs.size());
  for (std::size_t i = 0; i < recs.size(); ++i) {
    if (i == 0 || recs[i].v0 != recs[i - 1].v0 || recs[i].v1 != recs[i - 1].v1) {
      if (i > 0) edge_tri_offset_.push_back(edge_tri_.size());
      edges_.push_back({recs[i].v0, recs[i].v1});
    }
    const auto e = static_cast<std::uint32_t>(edges_.size() - 1);
    triangle_edges_[recs[i].tri][recs[i].k] = e;
    if (edge_tri_.size() == edge_tri_offset_.back() || edge_tri_.back() != recs[i].tri) {
      edge_tri_.push_back(recs[i].tri);
    }
  }
  if (!recs.empty()) edge_tri_offset_.push_back(edge_tri_.size());

  // Vertex → triangles (a triangle repeating a vertex is listed once for it).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> vt;
  vt.reserve(3 * nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = triangles_[t];
    for (int k = 0; k < 3; ++k) {
      if ((k > 0 && tri[k] == tri[0]) || (k == 2 && tri[2] == tri[1])) continue;
      vt.emplace_back(tri[k], static_cast<std::uint32_t>(t));
    }
  }
  std::sort(vt.begin(), vt.end());
  vertex_tri_offset_.assign(nv + 1, 0);
  vertex_tri_.resize(vt.size());
  for (std::size_t i = 0; i < vt.size(); ++i) {
    ++vertex_tri_offset_[vt[i].first + 1];
    vertex_tri_[i] = vt[i].second;
  }
  for (std::size_t v = 0; v < nv; ++v)
    vertex_tri_offset_[v + 1] += vertex_tri_offset_[v];
}

std::array<Vec3, 3> TriangleMesh::corners(std::size_t t) const {
  const auto& tri = triangles_[t];
  return {vertices_[tri[0]], vertices_[tri[1]], vertices_[tri[2]]};
}

Aabb TriangleMesh::triangle_bounds(std::size_t t) const {
  Aabb b;
  for (const Vec3& p : corners(t))
    b.expand(p);
  return b;
}

std::vector<std::uint32_t> TriangleMesh::edge_triangles(std::size_t e) const {
  return {edge_tri_.begin() + static_cast<std::ptrdiff_t>(edge_tri_offset_[e]),
          edge_tri_.begin() + static_cast<std::ptrdiff_t>(edge_tri_offset_[e + 1])};
}

std::vector<std::uint32_t> TriangleMesh::vertex_triangles(std::size_t v) const {
  return {vertex_tri_.begin() + static_cast<std::ptrdiff_t>(vertex_tri_offset_[v]),
          vertex_tri_.begin() + static_cast<std::ptrdiff_t>(vertex_tri_offset_[v + 1])};
}

bool TriangleMesh::is_closed() const {
  if (edges_.empty()) return false;
  for (std::size_t e = 0; e < edges_.size(); ++e) {
    if (edge_triangle_count(e) != 2) return false;
  }
  return true;
}

std::size_t TriangleMesh::boundary_edge_count() const {
  std::size_t n = 0;
  for (std::size_t e = 0; e < edges_.size(); ++e)
    n += edge_triangle_count(e) == 1 ? 1 : 0;
  return n;
}

std::size_t TriangleMesh::non_manifold_edge_count() const {
  std::size_t n = 0;
  for (std::size_t e = 0; e < edges_.size(); ++e)
    n += edge_triangle_count(e) > 2 ? 1 : 0;
  return n;
}

bool TriangleMesh::is_consistently_oriented() const {
  for (std::size_t e = 0; e < edges_.size(); ++e) {
    if (edge_triangle_count(e) != 2) continue;
    const std::uint32_t t0 = edge_tri_[edge_tri_offset_[e]];
    const std::uint32_t t1 = edge_tri_[edge_tri_offset_[e] + 1];
    // Direction in which each triangle traverses the edge (+1: v0 → v1).
    auto direction = [&](std::uint32_t t) {
      const auto& tri = triangles_[t];
      for (int k = 0; k < 3; ++k) {
        if (tri[k] == edges_[e].v0 && tri[(k + 1) % 3] == edges_[e].v1) return 1;
        if (tri[k] == edges_[e].v1 && tri[(k + 1) % 3] == edges_[e].v0) return -1;
      }
      return 0;
    };
    if (direction(t0) + direction(t1) != 0) return false;
  }
  return true;
}

double TriangleMesh::signed_volume() const {
  // Sum in long double: the drum's tetrahedra are large and nearly cancel pairwise.
  long double v = 0.0L;
  for (std::size_t t = 0; t < triangles_.size(); ++t) {
    const auto c = corners(t);
    v += static_cast<long double>(dot(c[0], cross(c[1], c[2])));
  }
  return static_cast<double>(v / 6.0L);
}

double TriangleMesh::total_area() const {
  return std::accumulate(areas_.begin(), areas_.end(), 0.0);
}

void validate_mesh(const TriangleMesh& mesh, const MeshLimits& limits, std::string_view source) {
  const std::string src(source);
  if (mesh.num_triangles() == 0) throw InputError(src + ": the mesh contains no triangles");
  if (mesh.num_triangles() > limits.max_triangles) {
    throw InputError(src + ": the mesh has " + std::to_string(mesh.num_triangles()) +
                     " triangles, more than the limit of " + std::to_string(limits.max_triangles));
  }
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
    if (!finite(mesh.vertex(v))) {
      throw InputError(src + ": vertex " + std::to_string(v) + " has a non-finite coordinate " +
                       format_vec(mesh.vertex(v)));
    }
  }
  const Vec3 ext = mesh.bounds().extent();
  const double size = std::max({ext.x, ext.y, ext.z});
  if (size < limits.min_extent_m || size > limits.max_extent_m) {
    std::ostringstream s;
    s << src << ": the mesh is " << size << " m across (bounding box " << format_vec(ext)
      << " m); allowed is " << limits.min_extent_m << " to " << limits.max_extent_m
      << " m — check the unit scale (e.g. scale = 0.001 for a file in mm)";
    throw InputError(s.str());
  }
  const double min_area = limits.degenerate_area_rel * size * size;
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    if (!(mesh.area(t) > min_area)) {
      const auto c = mesh.corners(t);
      std::ostringstream s;
      s << src << ": triangle " << t << " is degenerate (area " << mesh.area(t) << " m²; corners "
        << format_vec(c[0]) << ", " << format_vec(c[1]) << ", " << format_vec(c[2]) << ")";
      throw InputError(s.str());
    }
  }
  {
    std::vector<std::pair<TriangleMesh::Triangle, std::size_t>> keys(mesh.num_triangles());
    for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
      auto k = mesh.triangle(t);
      std::sort(k.begin(), k.end());
      keys[t] = {k, t};
    }
    std::sort(keys.begin(), keys.end());
    for (std::size_t i = 1; i < keys.size(); ++i) {
      if (keys[i].first == keys[i - 1].first) {
        throw InputError(src + ": triangles " + std::to_string(keys[i - 1].second) + " and " +
                         std::to_string(keys[i].second) +
                         " are duplicates (the same three vertices)");
      }
    }
  }
  if (limits.require_closed) {
    const std::size_t open = mesh.boundary_edge_count();
    const std::size_t nonman = mesh.non_manifold_edge_count();
    if (open > 0 || nonman > 0) {
      std::ostringstream s;
      s << src << ": the mesh is not a closed shell: " << open
        << " edge(s) belong to one triangle only and " << nonman
        << " edge(s) to three or more; a closed drum (shell with end walls) needs every edge "
           "shared by exactly two triangles";
      for (std::size_t e = 0; e < mesh.num_edges(); ++e) {
        if (mesh.edge_triangle_count(e) != 2) {
          s << " (first: edge between vertices " << mesh.edges()[e].v0 << ' '
            << format_vec(mesh.vertex(mesh.edges()[e].v0)) << " and " << mesh.edges()[e].v1 << ' '
            << format_vec(mesh.vertex(mesh.edges()[e].v1)) << ")";
          break;
        }
      }
      throw InputError(s.str());
    }
    if (!mesh.is_consistently_oriented()) {
      throw InputError(src +
                       ": the triangles are not consistently oriented (some neighbours are "
                       "wound the same way along their shared edge); fix the normals");
    }
  }
}

TriangleMesh flipped(const TriangleMesh& mesh) {
  std::vector<TriangleMesh::Triangle> tris = mesh.triangles();
  for (auto& t : tris)
    std::swap(t[1], t[2]);
  return TriangleMesh(mesh.vertices(), std::move(tris));
}

double axis_facing_score(const TriangleMesh& mesh) {
  double num = 0.0;
  double den = 0.0;
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const auto c = mesh.corners(t);
    const Vec3 g = (c[0] + c[1] + c[2]) / 3.0;
    const Vec3 rp{g.x, g.y, 0.0};
    const double rl = norm(rp);
    const Vec3& n = mesh.normal(t);
    if (rl <= 0.0 || std::abs(n.z) > 0.999) continue;
    num += mesh.area(t) * dot(n, -rp) / rl;
    den += mesh.area(t);
  }
  return den > 0.0 ? num / den : 0.0;
}

}  // namespace sagmill::dem
