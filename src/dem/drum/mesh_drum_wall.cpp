#include "sagmill/dem/drum/mesh_drum_wall.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dem/engine/state_bytes.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {

namespace {

// d rounded down to a float, so that a distance test against it never skips a triangle
// that the exact distance would keep.
float float_below(double d) {
  float f = static_cast<float>(d);
  if (static_cast<double>(f) > d) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}

}  // namespace

void MeshDrumWall::append_by_distance(const std::vector<std::uint32_t>& ids,
                                      const std::vector<double>& dist,
                                      std::vector<std::uint32_t>& out_ids,
                                      std::vector<float>& out_dist) {
  thread_local std::vector<std::pair<double, std::uint32_t>> keyed;
  keyed.clear();
  for (std::size_t k = 0; k < ids.size(); ++k)
    keyed.emplace_back(dist[k], ids[k]);
  std::sort(keyed.begin(), keyed.end());
  for (const auto& [d, id] : keyed) {
    out_ids.push_back(id);
    out_dist.push_back(float_below(d));
  }
}

MeshDrumWall::MeshDrumWall(TriangleMesh mesh, std::shared_ptr<const DrumMotion> motion,
                           int material, MeshDrumWallOptions options)
    : mesh_(std::make_unique<TriangleMesh>(std::move(mesh))),
      motion_(std::move(motion)),
      material_(material),
      options_(options) {
  if (!motion_) throw InputError("drum wall: no drum motion given");
  if (mesh_->empty()) throw InputError("drum wall: the mesh has no triangles");
  features_ = std::make_unique<MeshFeatures>(*mesh_, options_.coplanar_tolerance_rad,
                                             options_.smooth_angle_rad);
  bvh_ = std::make_unique<MeshBvh>(*mesh_);
  offset_.assign(1, 0);
}

MeshDrumWall::~MeshDrumWall() = default;

void MeshDrumWall::rebuild(std::size_t n, const double* x, const double* y, const double* z,
                           const double* radius, double skin) {
  skin_ = std::max(skin, 0.0);
  allowance_ = options_.rotation_allowance_m >= 0.0 ? options_.rotation_allowance_m : skin_;
  const DrumMotion& motion = *motion_;
  theta_at_rebuild_ = motion.angle();
  // Drum-frame motion of a centre until the next rebuild, and the slack of a new cache.
  const double bound = skin_ + allowance_;
  const double extra = options_.persistence_m >= 0.0 ? options_.persistence_m : 0.25 * skin_;
  old_offset_.swap(offset_);
  old_ids_.swap(ids_);
  old_dist_.swap(dist_);
  const std::size_t old_n = old_offset_.empty() ? 0 : old_offset_.size() - 1;
  centre0_.resize(n);
  reach_.resize(n);
  offset_.assign(n + 1, 0);
  wide_.resize(n);
  const double tol = features_->length_tolerance();
  const double wide_skin = bound + extra + skin_;
  // Candidates per block of spheres into the block's own (reused) buffer, then one prefix
  // sum and copy: no allocation per sphere.
  constexpr std::size_t kBlock = 256;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  if (block_.size() < blocks) block_.resize(blocks);
  double max_rho = 0.0;
  std::size_t kept = 0;
  const auto count = static_cast<std::ptrdiff_t>(blocks);
#pragma omp parallel for schedule(dynamic, 1) reduction(max : max_rho) reduction(+ : kept)
  for (std::ptrdiff_t b = 0; b < count; ++b) {
    thread_local std::vector<std::uint32_t> found;
    thread_local std::vector<double> found_dist;
    std::vector<std::uint32_t>& ids = block_[static_cast<std::size_t>(b)].ids;
    std::vector<float>& dist = block_[static_cast<std::size_t>(b)].dist;
    ids.clear();
    dist.clear();
    const std::size_t begin = static_cast<std::size_t>(b) * kBlock;
    const std::size_t end = std::min(n, begin + kBlock);
    for (std::size_t i = begin; i < end; ++i) {
      const Vec3 c = motion.to_drum({x[i], y[i], z[i]});
      max_rho = std::max(max_rho, std::hypot(c.x, c.y));
      const std::size_t first = ids.size();
      if (i < old_n && radius[i] + norm(c - centre0_[i]) + bound <= reach_[i]) {
        // Still valid through the next interval: keep it.
        ids.insert(ids.end(), old_ids_.begin() + static_cast<std::ptrdiff_t>(old_offset_[i]),
                   old_ids_.begin() + static_cast<std::ptrdiff_t>(old_offset_[i + 1]));
        dist.insert(dist.end(), old_dist_.begin() + static_cast<std::ptrdiff_t>(old_offset_[i]),
                    old_dist_.begin() + static_cast<std::ptrdiff_t>(old_offset_[i + 1]));
        offset_[i + 1] = ids.size() - first;
        ++kept;
        continue;
      }
      centre0_[i] = c;
      const double need = radius[i] + (bound + extra);
      // The cache: all triangles within `need` of c, taken from the wide ball when it holds
      // that sphere (margin 4 tol for rounding), else from a new, wider BVH query that
      // becomes the wide ball.
      WideBall& wb = wide_[i];
      if (!(norm(c - wb.centre) + need + 4.0 * tol <= wb.radius)) {
        bvh_->candidates(c, radius[i], wide_skin, wb.ids);
        wb.centre = c;
        wb.radius = radius[i] + wide_skin;
      }
      bvh_->filter_candidates(c, radius[i], bound + extra, wb.ids.data(), wb.ids.size(), found,
                              &found_dist);
      // No triangle within `need`: every triangle is at least the distance field's bound
      // away, so the empty cache holds up to there.
      reach_[i] = found.empty() ? std::max(need, bvh_->distance_lower_bound(c)) : need;
      offset_[i + 1] = found.size();
      append_by_distance(found, found_dist, ids, dist);
    }
  }
  max_rho_ = max_rho;
  kept_ = kept;
  for (std::size_t i = 0; i < n; ++i)
    offset_[i + 1] += offset_[i];
  ids_.resize(offset_.back());
  dist_.resize(offset_.back());
  for (std::size_t b = 0; b < blocks; ++b) {
    std::copy(block_[b].ids.begin(), block_[b].ids.end(),
              ids_.begin() + static_cast<std::ptrdiff_t>(offset_[b * kBlock]));
    std::copy(block_[b].dist.begin(), block_[b].dist.end(),
              dist_.begin() + static_cast<std::ptrdiff_t>(offset_[b * kBlock]));
  }
  stale_.store(0, std::memory_order_relaxed);
}

void MeshDrumWall::reorder(const std::vector<std::uint32_t>& order) {
  const std::size_t n = order.size();
  if (offset_.size() != n + 1 || centre0_.size() != n || dist_.size() != ids_.size())
    return;  // no cache of these spheres
  std::vector<std::size_t> offset(n + 1, 0);
  std::vector<std::uint32_t> ids;
  std::vector<float> dist;
  ids.reserve(ids_.size());
  dist.reserve(dist_.size());
  std::vector<Vec3> centre0(n);
  std::vector<double> reach(n);
  std::vector<WideBall> wide(wide_.size() == n ? n : 0);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t o = order[k];
    ids.insert(ids.end(), ids_.begin() + static_cast<std::ptrdiff_t>(offset_[o]),
               ids_.begin() + static_cast<std::ptrdiff_t>(offset_[o + 1]));
    dist.insert(dist.end(), dist_.begin() + static_cast<std::ptrdiff_t>(offset_[o]),
                dist_.begin() + static_cast<std::ptrdiff_t>(offset_[o + 1]));
    offset[k + 1] = ids.size();
    centre0[k] = centre0_[o];
    reach[k] = reach_[o];
    if (!wide.empty()) wide[k] = std::move(wide_[o]);
  }
  offset_.swap(offset);
  ids_.swap(ids);
  dist_.swap(dist);
  centre0_.swap(centre0);
  reach_.swap(reach);
  wide_.swap(wide);
}

void MeshDrumWall::find_contacts(std::size_t i, const Vec3& centre, double radius,
                                 std::vector<WallContact>& out) const {
  const DrumMotion& motion = *motion_;
  const Vec3 c = motion.to_drum(centre);
  const std::size_t first = out.size();
  const double moved = i < centre0_.size() ? norm(c - centre0_[i]) : 0.0;
  if (i < centre0_.size() && radius + moved <= reach_[i]) {
    const std::size_t begin = offset_[i], end = offset_[i + 1];
    if (begin == end) return;  // nothing within reach: most of the charge, most steps
    // A cached triangle d from centre0 is at least d − moved from the sphere's centre
    // (triangle inequality), and one r + 3 tol + 2 (r + 2 tol) δ or more away can yield no
    // contact (nor one of its patch, edge or vertex: the rules' lateral slack, δ the patches'
    // deviation from flat; see sphere_mesh_contacts). The cache is nearest first, so the
    // triangles in reach are a prefix, empty for a sphere one layer in from the liner.
    // sphere_mesh_contacts takes its candidates in any order: the contacts and their order
    // are the same as from the whole cache.
    const double tol = features_->length_tolerance();
    const double out_of_reach =
        radius + moved + 3.0 * tol + 2.0 * (radius + 2.0 * tol) * features_->patch_deviation();
    std::size_t in_reach = begin;
    while (in_reach < end && static_cast<double>(dist_[in_reach]) < out_of_reach)
      ++in_reach;
    if (in_reach == begin) return;
    sphere_mesh_contacts(*features_, ids_.data() + begin, in_reach - begin, c, radius, out);
  } else {
    thread_local std::vector<std::uint32_t> direct;
    bvh_->candidates(c, radius, 0.0, direct);
    sphere_mesh_contacts(*features_, direct.data(), direct.size(), c, radius, out);
    stale_.fetch_add(1, std::memory_order_relaxed);
  }
  for (std::size_t k = first; k < out.size(); ++k) {
    WallContact& w = out[k];
    w.point = motion.to_world(w.point);
    w.normal = motion.to_world(w.normal);
    w.wall_velocity = motion.wall_velocity(w.point);
    w.wall_angular_velocity = motion.angular_velocity();
  }
}

void MeshDrumWall::mark_reachable(std::size_t n, const double*, const double*, const double*,
                                  const double*, double, std::uint8_t* reach) const {
  // Called right after rebuild() with the same centres; a sphere the cache has not seen
  // (never the case through the engine) is marked, so its find_contacts falls back to the
  // BVH.
  const auto nn = static_cast<long>(n);
#pragma omp parallel for schedule(static) if (nn >= 4096)
  for (long q = 0; q < nn; ++q) {
    const auto i = static_cast<std::size_t>(q);
    if (i + 1 >= offset_.size() || offset_[i + 1] > offset_[i]) reach[i] = 1;
  }
}

std::vector<std::uint32_t> MeshDrumWall::cached_candidates(std::size_t i) const {
  if (i + 1 >= offset_.size()) return {};
  std::vector<std::uint32_t> ids(ids_.begin() + static_cast<std::ptrdiff_t>(offset_[i]),
                                 ids_.begin() + static_cast<std::ptrdiff_t>(offset_[i + 1]));
  std::sort(ids.begin(), ids.end());
  return ids;
}

bool MeshDrumWall::needs_rebuild() const {
  if (centre0_.empty()) return false;
  // A sphere may sit skin/2 further out than any cached centre by now: |Δθ| times that
  // radius bounds how far the rotation alone moved it in the drum frame.
  return std::abs(motion_->angle() - theta_at_rebuild_) * (max_rho_ + 0.5 * skin_) >
         0.5 * skin_ + allowance_;
}

// --- checkpoint ----------------------------------------------------------------

std::string MeshDrumWall::save_state() const {
  detail::ByteWriter w;
  // The pose as the wall's own frame held it before the DrumMotion: "driven" (set from
  // outside, as now always), the engine time, θ, ω.
  w.scalar(static_cast<std::uint8_t>(1));
  w.scalar(pose_time_);
  w.scalar(motion_->angle());
  w.scalar(motion_->omega());
  w.array(offset_);
  w.array(ids_);
  w.array(centre0_);
  w.array(reach_);
  w.scalar(skin_);
  w.scalar(allowance_);
  w.scalar(theta_at_rebuild_);
  w.scalar(max_rho_);
  w.scalar(static_cast<std::uint64_t>(stale_queries()));
  return w.str();
}

struct MeshDrumWall::SavedCache {
  double pose_time = 0.0;
  std::vector<std::size_t> offset;
  std::vector<std::uint32_t> ids;
  std::vector<float> dist;
  std::vector<Vec3> centre0;
  std::vector<double> reach;
  double skin = 0.0, allowance = 0.0, theta_at_rebuild = 0.0, max_rho = 0.0;
  std::uint64_t stale = 0;
};

MeshDrumWall::SavedCache MeshDrumWall::read_state(const std::string& bytes) const {
  detail::ByteReader r(bytes, "the drum mesh wall");
  SavedCache c;
  auto finite = [&](const char* field, double v, double lo) {
    if (!(std::isfinite(v) && v >= lo)) {
      r.fail(std::string(field) + " is " + detail::num(v) + "; it must be finite" +
             (lo > -std::numeric_limits<double>::infinity() ? " and >= " + detail::num(lo) : ""));
    }
    return v;
  };
  constexpr double kAny = -std::numeric_limits<double>::infinity();
  // The pose: the motion's owner restores the motion (a file of an earlier build may say
  // "scheduled", 0, for a wall that followed its own schedule).
  const auto driven = r.scalar<std::uint8_t>("driven");
  if (driven > 1) r.fail("driven is " + std::to_string(driven) + ", not a flag (0 or 1)");
  c.pose_time = finite("pose time", r.scalar<double>("pose time"), 0.0);
  finite("theta", r.scalar<double>("theta"), kAny);
  finite("omega", r.scalar<double>("omega"), kAny);
  r.array("cache offsets", c.offset);
  r.array("cache ids", c.ids);
  r.array("cache centres", c.centre0);
  r.array("cache reaches", c.reach);
  c.skin = finite("skin", r.scalar<double>("skin"), 0.0);
  c.allowance = finite("rotation allowance", r.scalar<double>("rotation allowance"), 0.0);
  c.theta_at_rebuild = finite("theta at rebuild", r.scalar<double>("theta at rebuild"), kAny);
  c.max_rho = finite("largest cached radius", r.scalar<double>("largest cached radius"), 0.0);
  c.stale = r.scalar<std::uint64_t>("stale queries");
  r.finish();
  // The CSR: one range per cached sphere, from 0, never decreasing, to the id count (the
  // restore below and find_contacts walk the ranges unchecked).
  const std::size_t spheres = c.centre0.size();
  if (c.offset.size() != spheres + 1 || c.reach.size() != spheres) {
    r.fail("the cache has " + std::to_string(c.offset.size()) + " offsets and " +
           std::to_string(c.reach.size()) + " reaches for " + std::to_string(spheres) +
           " centres (needs one offset more than centres, one reach each)");
  }
  if (c.offset[0] != 0) r.fail("cache offset 0 is " + std::to_string(c.offset[0]) + ", not 0");
  for (std::size_t i = 0; i < spheres; ++i) {
    if (c.offset[i + 1] < c.offset[i]) {
      r.fail("cache offset " + std::to_string(i + 1) + " is " + std::to_string(c.offset[i + 1]) +
             ", below offset " + std::to_string(i) + " (" + std::to_string(c.offset[i]) +
             "): the offsets must not decrease");
    }
  }
  if (c.offset[spheres] != c.ids.size()) {
    r.fail("the last cache offset is " + std::to_string(c.offset[spheres]) + ", not the " +
           std::to_string(c.ids.size()) + " cached ids");
  }
  const std::size_t ntri = mesh_->num_triangles();
  for (std::size_t k = 0; k < c.ids.size(); ++k) {
    if (c.ids[k] >= ntri) {
      r.fail("cached id " + std::to_string(k) + " is triangle " + std::to_string(c.ids[k]) +
             "; the mesh has " + std::to_string(ntri));
    }
  }
  // Centres near the mesh (the drum frame; 4 × the mesh's largest side around its box covers
  // every centre the engine's domain allows), so that every distance below is finite.
  const Aabb box = mesh_->bounds();
  const Vec3 e = box.extent();
  const double margin = 4.0 * std::max({e.x, e.y, e.z});
  for (std::size_t i = 0; i < spheres; ++i) {
    const Vec3 p = c.centre0[i];
    if (!(p.x >= box.min.x - margin && p.x <= box.max.x + margin && p.y >= box.min.y - margin &&
          p.y <= box.max.y + margin && p.z >= box.min.z - margin && p.z <= box.max.z + margin)) {
      r.fail("cache centre " + std::to_string(i) + " (" + detail::num(p.x) + ", " +
             detail::num(p.y) + ", " + detail::num(p.z) + ") m lies more than " +
             detail::num(margin) + " m outside the mesh's bounding box");
    }
    finite("a cache reach", c.reach[i], 0.0);
  }
  // The distances from centre0 to the cached triangles, as rebuild() found them (same
  // arithmetic), and so the nearest-first order (a file of an earlier build may list a
  // cache in id order).
  c.dist.assign(c.ids.size(), 0.0f);
  std::vector<std::uint32_t> again, ids;
  std::vector<double> distances;
  std::vector<float> dist;
  for (std::size_t i = 0; i < spheres; ++i) {
    if (c.offset[i + 1] == c.offset[i]) continue;
    // filter_candidates wants ascending ids, each once.
    again.assign(c.ids.begin() + static_cast<std::ptrdiff_t>(c.offset[i]),
                 c.ids.begin() + static_cast<std::ptrdiff_t>(c.offset[i + 1]));
    std::sort(again.begin(), again.end());
    if (std::adjacent_find(again.begin(), again.end()) != again.end()) {
      r.fail("the cache of sphere " + std::to_string(i) + " lists a triangle twice");
    }
    bvh_->filter_candidates(c.centre0[i], 0.0, std::numeric_limits<double>::max(), again.data(),
                            again.size(), ids, &distances);
    if (ids.size() != again.size()) {
      r.fail("the cache of sphere " + std::to_string(i) + " holds " + std::to_string(again.size()) +
             " triangles, of which the mesh finds " + std::to_string(ids.size()));
    }
    dist.clear();
    again.clear();
    append_by_distance(ids, distances, again, dist);
    std::copy(again.begin(), again.end(), c.ids.begin() + static_cast<std::ptrdiff_t>(c.offset[i]));
    std::copy(dist.begin(), dist.end(), c.dist.begin() + static_cast<std::ptrdiff_t>(c.offset[i]));
  }
  return c;
}

void MeshDrumWall::check_state(const std::string& bytes) const {
  (void)read_state(bytes);
}

void MeshDrumWall::restore_state(const std::string& bytes) {
  SavedCache c = read_state(bytes);
  pose_time_ = c.pose_time;
  offset_ = std::move(c.offset);
  ids_ = std::move(c.ids);
  dist_ = std::move(c.dist);
  centre0_ = std::move(c.centre0);
  reach_ = std::move(c.reach);
  skin_ = c.skin;
  allowance_ = c.allowance;
  theta_at_rebuild_ = c.theta_at_rebuild;
  max_rho_ = c.max_rho;
  stale_.store(c.stale, std::memory_order_relaxed);
}

}  // namespace sagmill::dem
