#include "sagmill/dem/drum/mesh_bvh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dem/drum/bvh_bullet.hpp"
#include "sagmill/dem/drum/mesh_contact.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {

namespace {

// Bullet's quantized leaf stores the triangle index in 31 − MAX_NUM_PARTS_IN_BITS bits.
static_assert(MeshBvh::kMaxTrianglesPerTree == (std::size_t{1} << (31 - MAX_NUM_PARTS_IN_BITS)) - 1,
              "Bullet's quantized BVH changed its triangle-index width");

/// Bullet's btOptimizedBvh with a re-entrant query: the same stackless walk as
/// btQuantizedBvh::walkStacklessQuantizedTree, minus its store to the global
/// `maxIterations`. Reads only the node array and the quantization constants.
class ReentrantBvh : public btOptimizedBvh {
 public:
  BT_DECLARE_ALIGNED_ALLOCATOR();

  template <class Leaf>
  void walk(const btVector3& aabb_min, const btVector3& aabb_max, Leaf&& leaf) const {
    if (m_curNodeIndex <= 0) return;
    unsigned short qmin[3];
    unsigned short qmax[3];
    quantizeWithClamp(qmin, aabb_min, 0);
    quantizeWithClamp(qmax, aabb_max, 1);
    const btQuantizedBvhNode* node = &m_quantizedContiguousNodes[0];
    int index = 0;
    while (index < m_curNodeIndex) {
      const bool overlap = testQuantizedAabbAgainstQuantizedAabb(
          qmin, qmax, node->m_quantizedAabbMin, node->m_quantizedAabbMax);
      const bool is_leaf = node->isLeafNode();
      if (is_leaf && overlap) leaf(node->getTriangleIndex());
      if (overlap || is_leaf) {
        ++node;
        ++index;
      } else {
        const int escape = node->getEscapeIndex();
        node += escape;
        index += escape;
      }
    }
  }
};

struct Collector : btNodeOverlapCallback {
  std::vector<std::uint32_t>* out = nullptr;
  std::uint32_t base = 0;
  void processNode(int /*subPart*/, int triangleIndex) override {
    out->push_back(base + static_cast<std::uint32_t>(triangleIndex));
  }
};

btVector3 to_bt(const Vec3& v) {
  return btVector3(v.x, v.y, v.z);
}

/// A conservative distance field of the mesh on a uniform grid, for skipping the tree walk
/// where the mesh is far: most of a drum's charge at a rebuild. A cell is *occupied* when a
/// triangle's (slightly dilated) box overlaps it and its centre lies within half a cell
/// diagonal of the triangle's plane, so every point of every triangle lies in an occupied
/// cell. For any cell P and occupied cell Q whose indices differ by d_a along
/// axis a, two points of P and Q are at least h·√Σ max(|d_a| − 1, 0)² apart (the distance
/// between the two closed cells). `d2_` holds, per cell, the least such Σ over the
/// occupied cells within `kWindow` cells on every axis, capped at kWindow² (any occupied
/// cell further along some axis is at least kWindow·h away), as a 3-pass separable
/// min-plus transform. Hence dist(p, mesh) ≥ h·√d2(cell of p) − margin, the margin
/// covering the rounding of the cell index (1e-9 × the mesh size, far above it).
class FreeSpaceGrid {
 public:
  static constexpr int kWindow = 6;
  static constexpr std::size_t kTargetCells = std::size_t{1} << 21;

  void build(const Aabb& bounds, const std::vector<Aabb>& boxes, const std::vector<Vec3>& normals,
             const std::vector<Vec3>& points) {
    const Vec3 e = bounds.extent();
    const double size = std::max({e.x, e.y, e.z, 1e-3});
    eps_ = 1e-9 * size;
    margin_ = 4.0 * eps_;
    // Flat or thin meshes: give every axis a thickness of at least a thousandth of the size.
    const double ex = std::max(e.x, 1e-3 * size), ey = std::max(e.y, 1e-3 * size),
                 ez = std::max(e.z, 1e-3 * size);
    h_ = std::cbrt(ex * ey * ez / static_cast<double>(kTargetCells));
    inv_h_ = 1.0 / h_;
    lo_ = bounds.min - Vec3{h_, h_, h_};  // one free layer of cells around the mesh's box
    n_[0] = static_cast<int>(std::ceil(ex * inv_h_)) + 2;
    n_[1] = static_cast<int>(std::ceil(ey * inv_h_)) + 2;
    n_[2] = static_cast<int>(std::ceil(ez * inv_h_)) + 2;
    const std::size_t cells = static_cast<std::size_t>(n_[0]) * static_cast<std::size_t>(n_[1]) *
                              static_cast<std::size_t>(n_[2]);
    constexpr std::uint8_t kFar = kWindow * kWindow;
    std::vector<std::uint8_t> a(cells, kFar);
    // A cell that holds a point of triangle t has its centre within half a cell diagonal of
    // t's plane: mark the cells of t's box that pass this slab test (all of them for a
    // degenerate triangle), so that large inclined triangles do not fill their whole box.
    const double half_diagonal = 0.5 * std::sqrt(3.0) * h_ + eps_;
    for (std::size_t t = 0; t < boxes.size(); ++t) {
      const Aabb& b = boxes[t];
      const Vec3& n = normals[t];
      const Vec3& p0 = points[t];
      int l[3], u[3];
      cell_of(b.min - Vec3{eps_, eps_, eps_}, l);
      cell_of(b.max + Vec3{eps_, eps_, eps_}, u);
      for (int k = l[2]; k <= u[2]; ++k) {
        for (int j = l[1]; j <= u[1]; ++j) {
          for (int i = l[0]; i <= u[0]; ++i) {
            const Vec3 centre = lo_ + h_ * Vec3{i + 0.5, j + 0.5, k + 0.5};
            if (std::abs(dot(centre - p0, n)) <= half_diagonal) a[index(i, j, k)] = 0;
          }
        }
      }
    }
    // Separable min-plus transform with the per-axis cost f(d) = max(|d| − 1, 0)²: along
    // each axis, b[p] = min_d a[p ± d] + f(d), written as whole-row minima (vectorised).
    const std::size_t n0 = static_cast<std::size_t>(n_[0]);
    const std::size_t n1 = static_cast<std::size_t>(n_[1]);
    const std::size_t n2 = static_cast<std::size_t>(n_[2]);
    const std::size_t shape[3][3] = {{n1 * n2, n0, 1}, {n2, n1, n0}, {1, n2, n0 * n1}};
    std::vector<std::uint8_t> b;
    for (int axis = 0; axis < 3; ++axis) {
      // Cells as [outer][len][inner]: the axis runs with stride `inner`.
      const std::size_t outer = shape[axis][0], len = shape[axis][1], inner = shape[axis][2];
      b = a;
      for (std::size_t d = 1; d <= static_cast<std::size_t>(kWindow) && d < len; ++d) {
        const auto f = static_cast<std::uint8_t>((d - 1) * (d - 1));
        for (std::size_t o = 0; o < outer; ++o) {
          std::uint8_t* bo = b.data() + o * len * inner;
          const std::uint8_t* ao = a.data() + o * len * inner;
          // b[p] with a[p + d], and b[p + d] with a[p], for p + d < len: two contiguous runs
          // of (len − d)·inner cells.
          const std::size_t run = (len - d) * inner, shift = d * inner;
          std::uint8_t* lo = bo;
          std::uint8_t* hi = bo + shift;
          const std::uint8_t* alo = ao;
          const std::uint8_t* ahi = ao + shift;
          for (std::size_t q = 0; q < run; ++q) {
            const auto u = static_cast<std::uint8_t>(ahi[q] + f);
            lo[q] = u < lo[q] ? u : lo[q];
          }
          for (std::size_t q = 0; q < run; ++q) {
            const auto u = static_cast<std::uint8_t>(alo[q] + f);
            hi[q] = u < hi[q] ? u : hi[q];
          }
        }
      }
      for (std::uint8_t& v : b)
        v = v < kFar ? v : kFar;
      a.swap(b);
    }
    d2_ = std::move(a);
    for (int v = 0; v <= kFar; ++v)
      bound_[v] = h_ * std::sqrt(static_cast<double>(v)) - margin_;
  }

  /// A lower bound of the distance from p to the mesh (0 outside the grid).
  double lower_bound(const Vec3& p) const {
    if (d2_.empty()) return 0.0;
    const double fx = (p.x - lo_.x) * inv_h_, fy = (p.y - lo_.y) * inv_h_,
                 fz = (p.z - lo_.z) * inv_h_;
    if (!(fx >= 0.0 && fy >= 0.0 && fz >= 0.0 && fx < n_[0] && fy < n_[1] && fz < n_[2])) {
      return 0.0;
    }
    return bound_[d2_[index(static_cast<int>(fx), static_cast<int>(fy), static_cast<int>(fz))]];
  }

 private:
  void cell_of(const Vec3& p, int c[3]) const {
    const double f[3] = {(p.x - lo_.x) * inv_h_, (p.y - lo_.y) * inv_h_, (p.z - lo_.z) * inv_h_};
    for (int a = 0; a < 3; ++a) {
      c[a] = std::clamp(static_cast<int>(std::floor(f[a])), 0, n_[a] - 1);
    }
  }
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(n_[0]) *
               (static_cast<std::size_t>(j) +
                static_cast<std::size_t>(n_[1]) * static_cast<std::size_t>(k));
  }

  Vec3 lo_;
  double h_ = 1.0, inv_h_ = 1.0, eps_ = 0.0, margin_ = 0.0;
  int n_[3] = {0, 0, 0};
  std::vector<std::uint8_t> d2_;
  double bound_[kWindow * kWindow + 1] = {};
};

}  // namespace

struct MeshBvh::Impl {
  struct Tree {
    std::uint32_t first = 0;  // global id of the tree's triangle 0
    std::unique_ptr<btTriangleIndexVertexArray> arrays;
    std::unique_ptr<ReentrantBvh> bvh;
  };
  std::vector<btScalar> coords;  // x y z per vertex, owned for Bullet
  std::vector<int> indices;      // 3 per triangle
  std::vector<Vec3> vertices;
  std::vector<TriangleMesh::Triangle> triangles;
  std::vector<Aabb> boxes;
  std::vector<Tree> trees;
  FreeSpaceGrid free_space;

  void filter_sort(const Aabb& box, std::vector<std::uint32_t>& out) const {
    out.erase(std::remove_if(out.begin(), out.end(),
                             [&](std::uint32_t t) { return !boxes[t].overlaps(box); }),
              out.end());
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }
};

MeshBvh::MeshBvh(const TriangleMesh& mesh, std::size_t max_triangles_per_tree)
    : impl_(std::make_unique<Impl>()) {
  const std::size_t per_tree =
      std::max<std::size_t>(1, std::min(max_triangles_per_tree, kMaxTrianglesPerTree));
  if (mesh.empty()) throw InputError("MeshBvh: the mesh has no triangles");
  Impl& m = *impl_;
  m.vertices = mesh.vertices();
  m.triangles = mesh.triangles();
  m.coords.reserve(3 * mesh.num_vertices());
  for (const Vec3& v : mesh.vertices()) {
    m.coords.push_back(v.x);
    m.coords.push_back(v.y);
    m.coords.push_back(v.z);
  }
  m.indices.reserve(3 * mesh.num_triangles());
  m.boxes.reserve(mesh.num_triangles());
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    for (std::uint32_t v : mesh.triangle(t))
      m.indices.push_back(static_cast<int>(v));
    m.boxes.push_back(mesh.triangle_bounds(t));
  }
  const Aabb& b = mesh.bounds();
  for (std::size_t first = 0; first < mesh.num_triangles(); first += per_tree) {
    const std::size_t count = std::min(per_tree, mesh.num_triangles() - first);
    Impl::Tree tree;
    tree.first = static_cast<std::uint32_t>(first);
    tree.arrays = std::make_unique<btTriangleIndexVertexArray>(
        static_cast<int>(count), m.indices.data() + 3 * first, static_cast<int>(3 * sizeof(int)),
        static_cast<int>(mesh.num_vertices()), m.coords.data(),
        static_cast<int>(3 * sizeof(btScalar)));
    tree.bvh = std::make_unique<ReentrantBvh>();
    tree.bvh->build(tree.arrays.get(), /*useQuantizedAabbCompression=*/true, to_bt(b.min),
                    to_bt(b.max));
    m.trees.push_back(std::move(tree));
  }
  std::vector<Vec3> normals(mesh.num_triangles()), points(mesh.num_triangles());
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    normals[t] = mesh.normal(t);
    points[t] = mesh.vertex(mesh.triangle(t)[0]);
  }
  m.free_space.build(b, m.boxes, normals, points);
}

MeshBvh::~MeshBvh() = default;
MeshBvh::MeshBvh(MeshBvh&&) noexcept = default;
MeshBvh& MeshBvh::operator=(MeshBvh&&) noexcept = default;

std::size_t MeshBvh::num_triangles() const {
  return impl_->triangles.size();
}
std::size_t MeshBvh::num_trees() const {
  return impl_->trees.size();
}

double MeshBvh::distance_lower_bound(const Vec3& p) const {
  return impl_->free_space.lower_bound(p);
}

void MeshBvh::query_aabb(const Aabb& box, std::vector<std::uint32_t>& out) const {
  out.clear();
  const btVector3 lo = to_bt(box.min);
  const btVector3 hi = to_bt(box.max);
  for (const Impl::Tree& tree : impl_->trees) {
    const std::uint32_t base = tree.first;
    tree.bvh->walk(lo, hi, [&](int t) { out.push_back(base + static_cast<std::uint32_t>(t)); });
  }
  impl_->filter_sort(box, out);
}

void MeshBvh::query_aabb_bullet(const Aabb& box, std::vector<std::uint32_t>& out) const {
  out.clear();
  Collector collector;
  collector.out = &out;
  for (const Impl::Tree& tree : impl_->trees) {
    collector.base = tree.first;
    tree.bvh->reportAabbOverlappingNodex(&collector, to_bt(box.min), to_bt(box.max));
  }
  impl_->filter_sort(box, out);
}

void MeshBvh::candidates(const Vec3& centre, double radius, double skin,
                         std::vector<std::uint32_t>& out) const {
  const double reach = radius + skin;
  if (impl_->free_space.lower_bound(centre) > reach) {
    out.clear();  // no triangle within reach: skip the tree walk
    return;
  }
  Aabb box;
  box.min = centre - Vec3{reach, reach, reach};
  box.max = centre + Vec3{reach, reach, reach};
  query_aabb(box, out);
  const Impl& m = *impl_;
  const double reach2 = reach * reach;
  out.erase(std::remove_if(out.begin(), out.end(),
                           [&](std::uint32_t t) {
                             const auto& tri = m.triangles[t];
                             const ClosestPoint cp =
                                 closest_point_on_triangle(centre, m.vertices[tri[0]],
                                                           m.vertices[tri[1]], m.vertices[tri[2]]);
                             return norm2(centre - cp.point) > reach2;
                           }),
            out.end());
}

void MeshBvh::filter_candidates(const Vec3& centre, double radius, double skin,
                                const std::uint32_t* from, std::size_t n_from,
                                std::vector<std::uint32_t>& out,
                                std::vector<double>* distances) const {
  // The predicate of candidates(): exact box overlap with the query cube, then the exact
  // point–triangle distance, with the same arithmetic.
  out.clear();
  if (distances != nullptr) distances->clear();
  const double reach = radius + skin;
  Aabb box;
  box.min = centre - Vec3{reach, reach, reach};
  box.max = centre + Vec3{reach, reach, reach};
  const Impl& m = *impl_;
  const double reach2 = reach * reach;
  for (std::size_t k = 0; k < n_from; ++k) {
    const std::uint32_t t = from[k];
    if (!m.boxes[t].overlaps(box)) continue;
    const auto& tri = m.triangles[t];
    const ClosestPoint cp = closest_point_on_triangle(centre, m.vertices[tri[0]],
                                                      m.vertices[tri[1]], m.vertices[tri[2]]);
    const double d2 = norm2(centre - cp.point);
    if (d2 > reach2) continue;
    out.push_back(t);
    if (distances != nullptr) distances->push_back(std::sqrt(d2));
  }
}

}  // namespace sagmill::dem
