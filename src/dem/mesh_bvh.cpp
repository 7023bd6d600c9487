#include "sagmill/dem/mesh_bvh.hpp"

#include <algorithm>

#include "bvh_bullet.hpp"
#include "sagmill/dem/mesh_contact.hpp"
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

}  // namespace sagmill::dem
