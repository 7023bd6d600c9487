#include "sagmill/dem/drum/mesh_contact.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>

namespace sagmill::dem {

ClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Ericson, Real-Time Collision Detection, §5.1.5 ClosestPtPointTriangle: test the Voronoi
  // regions of the vertices, then of the edges, else the point projects inside the face.
  const Vec3 ab = b - a;
  const Vec3 ac = c - a;
  const Vec3 ap = p - a;
  const double d1 = dot(ab, ap);
  const double d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, TriangleRegion::vertex0};

  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp);
  const double d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return {b, TriangleRegion::vertex1};

  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return {a + v * ab, TriangleRegion::edge0};
  }

  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp);
  const double d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return {c, TriangleRegion::vertex2};

  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return {a + w * ac, TriangleRegion::edge2};
  }

  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + w * (c - b), TriangleRegion::edge1};
  }

  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom;
  const double w = vc * denom;
  return {a + ab * v + ac * w, TriangleRegion::face};
}

namespace {
constexpr std::uint64_t kNoPatch = ~0ull;
}

MeshFeatures::MeshFeatures(const TriangleMesh& mesh, double coplanar_tolerance_rad,
                           double smooth_angle_rad)
    : mesh_(&mesh), smooth_angle_(std::max(smooth_angle_rad, 0.0)) {
  const Vec3 diag = mesh.bounds().extent();
  tol_ = 1e-9 * std::max(norm(diag), 1e-3);
  const double cos_tol = std::cos(coplanar_tolerance_rad);
  cos_merge_ = std::cos(std::min(3.0 * smooth_angle_, 1.5));
  build_triangle_planes();
  find_patches(cos_tol);
  classify_edges(cos_tol);
  classify_vertices();
  merge_smooth_groups();
}

void MeshFeatures::build_triangle_planes() {
  const TriangleMesh& mesh = *mesh_;
  const std::size_t nt = mesh.num_triangles();
  planes_.resize(nt);
  edges_.assign(nt, TriangleEdges{});
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangle(t);
    planes_[t].point = mesh.vertex(tri[0]);
    planes_[t].normal = mesh.normal(t);
    if (norm2(mesh.normal(t)) == 0.0) continue;  // degenerate: no lateral test
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = mesh.vertex(tri[k]);
      const Vec3 m = cross(mesh.normal(t), mesh.vertex(tri[(k + 1) % 3]) - p);
      const double l = norm(m);
      if (l == 0.0) continue;
      edges_[t].inward[k] = m / l;
      edges_[t].offset[k] = dot(p, edges_[t].inward[k]);
    }
  }
}

// 1. Planar patches: flood fill through manifold edges from the lowest unassigned
//    triangle, comparing normals and plane offsets with the seed (no drift).
void MeshFeatures::find_patches(double cos_tol) {
  const TriangleMesh& mesh = *mesh_;
  const std::size_t nt = mesh.num_triangles();
  tri_patch_.assign(nt, kNoPatch);
  plane_normal_.assign(nt, Vec3{});
  plane_point_.assign(nt, Vec3{});
  std::deque<std::uint32_t> queue;
  for (std::size_t seed = 0; seed < nt; ++seed) {
    if (tri_patch_[seed] != kNoPatch) continue;
    ++num_patches_;
    const Vec3 n0 = mesh.normal(seed);
    const Vec3 p0 = mesh.vertex(mesh.triangle(seed)[0]);
    tri_patch_[seed] = make_feature_id(FeatureKind::patch, seed);
    plane_normal_[seed] = n0;
    plane_point_[seed] = p0;
    if (norm2(n0) == 0.0) continue;  // degenerate: a patch of its own
    queue.assign(1, static_cast<std::uint32_t>(seed));
    while (!queue.empty()) {
      const std::uint32_t u = queue.front();
      queue.pop_front();
      for (std::uint32_t e : mesh.triangle_edges(u)) {
        if (mesh.edge_triangle_count(e) != 2) continue;
        for (std::uint32_t w : mesh.edge_triangles(e)) {
          if (tri_patch_[w] != kNoPatch) continue;
          if (dot(mesh.normal(w), n0) < cos_tol) continue;
          bool in_plane = true;
          for (std::uint32_t v : mesh.triangle(w)) {
            in_plane = in_plane && std::abs(dot(mesh.vertex(v) - p0, n0)) <= tol_;
          }
          if (!in_plane) continue;
          tri_patch_[w] = tri_patch_[seed];
          plane_normal_[w] = n0;
          plane_point_[w] = p0;
          queue.push_back(w);
        }
      }
    }
  }

  // Largest difference between a triangle's own normal and its patch's (≤ ~ the coplanar
  // tolerance): the lateral test of sphere_mesh_contacts() allows for it.
  for (std::size_t t = 0; t < nt; ++t) {
    patch_deviation_ = std::max(patch_deviation_, norm(mesh.normal(t) - plane_normal_[t]));
  }
}

// 2. Edges: inside a patch, or on the crease line between two patches (one id per patch
//    pair), or on a boundary / non-manifold edge.
void MeshFeatures::classify_edges(double cos_tol) {
  const TriangleMesh& mesh = *mesh_;
  const std::size_t ne = mesh.num_edges();
  edge_feature_.assign(ne, 0);
  crease_patches_.assign(ne, {kNoPatch, kNoPatch});
  std::map<std::array<std::uint64_t, 2>, std::uint64_t> crease_of_pair;
  for (std::size_t e = 0; e < ne; ++e) {
    const auto tris = mesh.edge_triangles(e);
    if (tris.size() == 2 && tri_patch_[tris[0]] == tri_patch_[tris[1]]) {
      edge_feature_[e] = tri_patch_[tris[0]];
      continue;
    }
    std::array<std::uint64_t, 2> key{tri_patch_[tris[0]],
                                     tris.size() >= 2 ? tri_patch_[tris[1]] : kNoPatch};
    if (key[0] > key[1]) std::swap(key[0], key[1]);
    crease_patches_[e] = key;
    std::uint64_t id = make_feature_id(FeatureKind::crease, e);
    // Two planar patches meet on one straight line: all their shared edges are one crease.
    // A boundary edge, a non-manifold edge, or an edge between (anti)parallel patches (a
    // folded fin) is a crease of its own.
    const bool line =
        tris.size() == 2 && std::abs(dot(plane_normal_[tris[0]], plane_normal_[tris[1]])) < cos_tol;
    if (line) {
      auto [it, inserted] = crease_of_pair.emplace(key, id);
      if (inserted) ++num_creases_;
      id = it->second;
    } else {
      ++num_creases_;
    }
    edge_feature_[e] = id;
  }
}

// 3. Vertices: inside one patch, on one straight crease, or a corner.
void MeshFeatures::classify_vertices() {
  const TriangleMesh& mesh = *mesh_;
  const std::size_t nv = mesh.num_vertices();
  vertex_feature_.assign(nv, 0);
  corner_slot_.assign(nv, 0);
  corner_offset_.assign(1, 0);
  for (std::size_t v = 0; v < nv; ++v) {
    std::vector<std::uint64_t> patches;
    std::vector<std::uint64_t> creases;
    for (std::uint32_t t : mesh.vertex_triangles(v)) {
      patches.push_back(tri_patch_[t]);
      const auto& tri = mesh.triangle(t);
      for (int k = 0; k < 3; ++k) {
        const auto& edge = mesh.edges()[mesh.triangle_edges(t)[k]];
        if (edge.v0 != v && edge.v1 != v) continue;
        const std::uint64_t f = edge_feature_[mesh.triangle_edges(t)[k]];
        if (feature_kind(f) == FeatureKind::crease) creases.push_back(f);
      }
      (void)tri;
    }
    std::sort(patches.begin(), patches.end());
    patches.erase(std::unique(patches.begin(), patches.end()), patches.end());
    std::sort(creases.begin(), creases.end());
    creases.erase(std::unique(creases.begin(), creases.end()), creases.end());
    if (patches.empty()) continue;  // unused vertex
    if (creases.empty() && patches.size() == 1) {
      vertex_feature_[v] = patches[0];
    } else if (creases.size() == 1 && patches.size() <= 2) {
      vertex_feature_[v] = creases[0];
    } else {
      vertex_feature_[v] = make_feature_id(FeatureKind::corner, v);
      corner_slot_[v] = static_cast<std::uint32_t>(corner_offset_.size() - 1);
      corner_nb_.insert(corner_nb_.end(), patches.begin(), patches.end());
      corner_nb_.insert(corner_nb_.end(), creases.begin(), creases.end());
      corner_offset_.push_back(corner_nb_.size());
      ++num_corners_;
    }
  }
}

// 4. Smooth groups: union of patches across creases flatter than smooth_angle_ (union-find
//    on the patches' seed triangles, the lowest seed as the root).
void MeshFeatures::merge_smooth_groups() {
  const TriangleMesh& mesh = *mesh_;
  const std::size_t nt = mesh.num_triangles();
  const std::size_t ne = mesh.num_edges();
  const std::size_t nv = mesh.num_vertices();
  std::vector<std::uint32_t> parent(nt);
  for (std::size_t t = 0; t < nt; ++t)
    parent[t] = static_cast<std::uint32_t>(t);
  auto find = [&](std::uint32_t a) {
    while (parent[a] != a)
      a = parent[a] = parent[parent[a]];
    return a;
  };
  const double cos_smooth = std::cos(smooth_angle_);
  for (std::size_t e = 0; e < ne && smooth_angle_ > 0.0; ++e) {
    if (feature_kind(edge_feature_[e]) != FeatureKind::crease) continue;
    const auto tris = mesh.edge_triangles(e);
    if (tris.size() != 2) continue;
    if (dot(plane_normal_[tris[0]], plane_normal_[tris[1]]) <= cos_smooth) continue;
    const std::uint32_t a = find(static_cast<std::uint32_t>(feature_index(tri_patch_[tris[0]])));
    const std::uint32_t b = find(static_cast<std::uint32_t>(feature_index(tri_patch_[tris[1]])));
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  tri_group_.resize(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const std::uint32_t root = find(static_cast<std::uint32_t>(feature_index(tri_patch_[t])));
    tri_group_[t] = make_feature_id(FeatureKind::patch, root);
    if (root == t) ++num_groups_;
  }
  // A crease is inside a group when both its triangles are (boundary and non-manifold edges
  // stay sharp); a corner when all its triangles and creases are.
  edge_group_.assign(ne, kNoPatch);
  for (std::size_t e = 0; e < ne; ++e) {
    const auto tris = mesh.edge_triangles(e);
    if (tris.size() == 2 && tri_group_[tris[0]] == tri_group_[tris[1]]) {
      edge_group_[e] = tri_group_[tris[0]];
    }
  }
  vertex_group_.assign(nv, kNoPatch);
  for (std::size_t v = 0; v < nv; ++v) {
    const auto tris = mesh.vertex_triangles(v);
    if (tris.empty()) continue;
    std::uint64_t g = tri_group_[tris[0]];
    for (std::uint32_t t : tris)
      g = tri_group_[t] == g ? g : kNoPatch;
    const std::uint64_t f = vertex_feature_[v];
    if (feature_kind(f) == FeatureKind::crease) g = edge_group_[feature_index(f)];
    if (feature_kind(f) == FeatureKind::corner) {
      for (std::uint64_t nb : corner_neighbours(v)) {
        if (feature_kind(nb) == FeatureKind::crease && edge_group_[feature_index(nb)] != g) {
          g = kNoPatch;
        }
      }
    }
    vertex_group_[v] = g;
  }
}

Vec3 MeshFeatures::edge_direction(std::size_t e) const {
  const auto& edge = mesh_->edges()[e];
  const Vec3 d = mesh_->vertex(edge.v1) - mesh_->vertex(edge.v0);
  const double l = norm(d);
  return l > 0.0 ? d / l : Vec3{};
}

std::uint64_t MeshFeatures::group_of_feature(std::uint64_t feature) const {
  const std::uint64_t i = feature_index(feature);
  switch (feature_kind(feature)) {
    case FeatureKind::patch:
      return tri_group_[i];
    case FeatureKind::crease:
      return edge_group_[i];
    default:
      return vertex_group_[i];
  }
}

std::vector<std::uint64_t> MeshFeatures::corner_neighbours(std::size_t v) const {
  if (feature_kind(vertex_feature_[v]) != FeatureKind::corner) return {};
  const std::size_t s = corner_slot_[v];
  return {corner_nb_.begin() + static_cast<std::ptrdiff_t>(corner_offset_[s]),
          corner_nb_.begin() + static_cast<std::ptrdiff_t>(corner_offset_[s + 1])};
}

namespace {

struct Candidate {
  std::uint64_t feature;
  double distance;  // signed plane distance for patches, |c − q| otherwise
  Vec3 point;
  Vec3 normal;
  std::uint32_t triangle;
  bool dropped;
};

}  // namespace

namespace {

/// Rule a and the per-feature candidate of one triangle that passed the plane test, merged
/// into `found` by rule b. Returns nothing: a triangle without a contact leaves `found` as it
/// was.
/// `inside`: the centre's foot lies more than tol inside every edge line of the triangle, so
/// the closest point is in the face (a margin far above the rounding of either test) and its
/// position is not needed: a face contact is its patch's analytic plane contact.
void add_candidate(const MeshFeatures& features, std::uint32_t t, const Vec3& centre, double radius,
                   double tol, bool inside, std::vector<Candidate>& found) {
  const TriangleMesh& mesh = features.mesh();
  const auto& tri = mesh.triangle(t);
  const Vec3& a = mesh.vertex(tri[0]);
  const Vec3& b = mesh.vertex(tri[1]);
  const Vec3& c = mesh.vertex(tri[2]);
  const Vec3& nt = mesh.normal(t);

  const ClosestPoint cp = inside ? ClosestPoint{centre, TriangleRegion::face}
                                 : closest_point_on_triangle(centre, a, b, c);
  std::uint64_t feature = 0;
  switch (cp.region) {
    case TriangleRegion::face:
      feature = features.patch_of(t);
      break;
    case TriangleRegion::edge0:
      feature = features.edge_feature(mesh.triangle_edges(t)[0]);
      break;
    case TriangleRegion::edge1:
      feature = features.edge_feature(mesh.triangle_edges(t)[1]);
      break;
    case TriangleRegion::edge2:
      feature = features.edge_feature(mesh.triangle_edges(t)[2]);
      break;
    case TriangleRegion::vertex0:
      feature = features.vertex_feature(tri[0]);
      break;
    case TriangleRegion::vertex1:
      feature = features.vertex_feature(tri[1]);
      break;
    case TriangleRegion::vertex2:
      feature = features.vertex_feature(tri[2]);
      break;
  }
  const Vec3 d = centre - cp.point;
  Candidate cand{feature, 0.0, {}, {}, t, false};
  if (feature_kind(feature) == FeatureKind::patch) {
    // Rule a: the analytic plane contact of the patch, if the foot lies in the patch.
    const Vec3& n = features.patch_normal(t);
    const double s = dot(centre - features.patch_point(t), n);
    if (s >= radius || s <= -radius) return;
    if (cp.region != TriangleRegion::face && norm(d - dot(d, n) * n) > tol) return;
    cand.distance = s;
    cand.point = centre - s * n;
    cand.normal = n;
  } else {
    const double dist = norm(d);
    if (dist >= radius) return;
    if (dot(d, nt) < 0.0) return;  // behind the triangle: the wall's far side
    const bool at_vertex = cp.region == TriangleRegion::vertex0 ||
                           cp.region == TriangleRegion::vertex1 ||
                           cp.region == TriangleRegion::vertex2;
    if (feature_kind(feature) == FeatureKind::crease && at_vertex) {
      // A vertex in the middle of a straight crease: only the foot on the line counts.
      const Vec3 dir = features.edge_direction(feature_index(feature));
      if (std::abs(dot(d, dir)) > tol) return;
    }
    cand.distance = dist;
    cand.point = cp.point;
    cand.normal = dist > 0.0 ? d / dist : nt;
  }
  // Rule b: one contact per feature, its closest member (ties: lowest triangle).
  for (Candidate& f : found) {
    if (f.feature != cand.feature) continue;
    if (cand.distance < f.distance || (cand.distance == f.distance && cand.triangle < f.triangle)) {
      f = cand;
    }
    return;
  }
  found.push_back(cand);
}

// Rules c and d for a sphere with more than one candidate contact (`found`, in triangle id
// order): drops the crease and corner contacts that a neighbouring patch already makes,
// merges what is left on one smooth group, and appends the result in feature order. Out of
// line: most spheres that touch the mesh touch one feature.
[[gnu::noinline]] void resolve_several(const MeshFeatures& features, std::vector<Candidate>& found,
                                       const Vec3& centre, double radius,
                                       std::vector<WallContact>& out) {
  // Rule c: a crease or corner contact is no local minimum when a neighbouring patch (or,
  // for a corner, crease) already touches the sphere.
  auto present = [&](std::uint64_t f) {
    for (const Candidate& x : found) {
      if (x.feature == f) return true;
    }
    return false;
  };
  for (Candidate& x : found) {
    const FeatureKind kind = feature_kind(x.feature);
    if (kind == FeatureKind::crease) {
      const std::size_t e = feature_index(x.feature);
      x.dropped = present(features.crease_patch(e, 0)) || present(features.crease_patch(e, 1));
    } else if (kind == FeatureKind::corner) {
      for (std::uint64_t nb : features.corner_neighbours(feature_index(x.feature))) {
        if (present(nb)) {
          x.dropped = true;
          break;
        }
      }
    }
  }
  // Rule d: the contacts left on one smooth group are one contact (the facets stand for one
  // curved surface): the largest overlap, the overlap-weighted mean normal, the group's id.
  struct Merged {
    std::uint64_t group;
    std::uint64_t feature;
    Vec3 first_normal;
    Vec3 sum;
    double overlap;
    Vec3 point;
    Vec3 normal;
    int members;
  };
  thread_local std::vector<Merged> merged;
  merged.clear();
  const double cos_merge = features.merge_cos();
  std::sort(found.begin(), found.end(),
            [](const Candidate& x, const Candidate& y) { return x.feature < y.feature; });
  for (const Candidate& x : found) {
    if (x.dropped) continue;
    const double overlap = radius - x.distance;
    const std::uint64_t g = features.group_of_feature(x.feature);
    Merged* into = nullptr;
    bool group_taken = false;
    if (g != kNoPatch) {
      for (Merged& m : merged) {
        if (m.group != g) continue;
        group_taken = true;
        if (dot(m.first_normal, x.normal) > cos_merge) {
          into = &m;
          break;
        }
      }
    }
    if (into) {
      into->sum += overlap * x.normal;
      into->members += 1;
      if (overlap > into->overlap) into->overlap = overlap;
      continue;
    }
    const std::uint64_t id = g != kNoPatch && !group_taken ? g : x.feature;
    merged.push_back({g, id, x.normal, overlap * x.normal, overlap, x.point, x.normal, 1});
  }
  const std::size_t first = out.size();
  for (const Merged& m : merged) {
    WallContact wc;
    wc.overlap = m.overlap;
    wc.feature = m.feature;
    if (m.members == 1) {
      wc.point = m.point;
      wc.normal = m.normal;
    } else {
      wc.normal = m.sum / norm(m.sum);
      wc.point = centre - (radius - m.overlap) * wc.normal;
    }
    out.push_back(wc);
  }
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end(),
            [](const WallContact& a, const WallContact& b) { return a.feature < b.feature; });
}

}  // namespace

void sphere_mesh_contacts(const MeshFeatures& features, const std::uint32_t* candidates,
                          std::size_t n_candidates, const Vec3& centre, double radius,
                          std::vector<WallContact>& out) {
  // Cheap rejection first, on the packed triangle planes (one cache line per triangle, no
  // indirection): a triangle whose plane is r or more from the centre cannot touch the
  // sphere. Most cached candidates end here; the rest of the function only runs for a
  // sphere that has at least one survivor. The test is the one the contact rule always
  // made (s = (c − a)·n_t with the same a and n_t), so the contacts are unchanged.
  const MeshFeatures::TrianglePlane* planes = features.triangle_planes();
  const MeshFeatures::TriangleEdges* edges = features.triangle_edges();
  std::vector<Candidate>* found_ptr = nullptr;
  const double tol = features.length_tolerance();
  const double reach2 = (radius + tol) * (radius + tol);
  // A flat-edge patch contact needs the foot within tol of the triangle measured across the
  // patch's normal, which may differ from the triangle's by patch_deviation (δ): that
  // contact has out ≤ tol + 2 (r + 2 tol) δ, so only a larger `out` may reject.
  const double lateral_min = 2.0 * tol + 2.0 * (radius + 2.0 * tol) * features.patch_deviation();
  for (std::size_t i = 0; i < n_candidates; ++i) {
    const std::uint32_t t = candidates[i];
    const MeshFeatures::TrianglePlane& pl = planes[t];
    const double s_tri = dot(centre - pl.point, pl.normal);
    if (s_tri >= radius || s_tri <= -radius) continue;
    // Lateral test: the centre's foot on the plane lies `out` beyond an edge line of the
    // triangle, so the sphere is at least √(s² + out²) from it. Beyond r + tol, and with
    // out above lateral_min, no rule can accept the triangle (a face contact needs out = 0,
    // a flat-edge or flat-vertex contact out ≤ lateral_min, an edge or vertex contact a
    // distance below r), so it is skipped before the exact closest point. Rounding here is
    // ~1e-16 m, far below tol (1e-9 × mesh size).
    const MeshFeatures::TriangleEdges& ed = edges[t];
    const double e0 = dot(centre, ed.inward[0]) - ed.offset[0];
    const double e1 = dot(centre, ed.inward[1]) - ed.offset[1];
    const double e2 = dot(centre, ed.inward[2]) - ed.offset[2];
    const double out_by = std::max({0.0, -e0, -e1, -e2});
    if (out_by > lateral_min && s_tri * s_tri + out_by * out_by > reach2) continue;
    if (found_ptr == nullptr) {
      thread_local std::vector<Candidate> found_tls;
      found_ptr = &found_tls;
      found_ptr->clear();
    }
    add_candidate(features, t, centre, radius, tol, std::min({e0, e1, e2}) > tol, *found_ptr);
  }
  if (found_ptr == nullptr || found_ptr->empty()) return;
  std::vector<Candidate>& found = *found_ptr;
  // The rules below see the candidates in triangle id order, whatever order the caller's
  // list had (the drum wall's caches are nearest first): the same contacts in the same order.
  if (found.size() > 1) {
    std::sort(found.begin(), found.end(),
              [](const Candidate& a, const Candidate& b) { return a.triangle < b.triangle; });
  }

  if (found.size() == 1) {
    // Rules c and d with a single contact: nothing to drop (a crease's or corner's
    // neighbours are patches and creases, none of them present) and nothing to merge; the
    // contact takes its smooth group's id when it has one.
    const Candidate& x = found.front();
    const std::uint64_t g = features.group_of_feature(x.feature);
    WallContact wc;
    wc.overlap = radius - x.distance;
    wc.feature = g != kNoPatch ? g : x.feature;
    wc.point = x.point;
    wc.normal = x.normal;
    out.push_back(wc);
    return;
  }

  resolve_several(features, found, centre, radius, out);
}

}  // namespace sagmill::dem
