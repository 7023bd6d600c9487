#include "sagmill/dem/engine/particles.hpp"

#include "dem/engine/parallel.hpp"

namespace sagmill::dem {
namespace {

template <class T>
void permute_one(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::vector<T>& tmp) {
  tmp.resize(v.size());
  const auto n = static_cast<long>(v.size());
#pragma omp parallel for schedule(static) if (n >= detail::kParallelMin)
  for (long k = 0; k < n; ++k)
    tmp[static_cast<std::size_t>(k)] = v[order[static_cast<std::size_t>(k)]];
  v.swap(tmp);
}

template <class T>
std::size_t cap(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

}  // namespace

void ParticleData::push_back(const Vec3& pos, const Vec3& vel, const Vec3& omega, double r,
                             double m, double inert, std::int32_t mat, std::uint64_t stable_id) {
  x.push_back(pos.x);
  y.push_back(pos.y);
  z.push_back(pos.z);
  vx.push_back(vel.x);
  vy.push_back(vel.y);
  vz.push_back(vel.z);
  wx.push_back(omega.x);
  wy.push_back(omega.y);
  wz.push_back(omega.z);
  fx.push_back(0.0);
  fy.push_back(0.0);
  fz.push_back(0.0);
  tx.push_back(0.0);
  ty.push_back(0.0);
  tz.push_back(0.0);
  radius.push_back(r);
  mass.push_back(m);
  inertia.push_back(inert);
  material.push_back(mat);
  id.push_back(stable_id);
}

void ParticleData::permute(const std::vector<std::uint32_t>& order) {
  std::vector<double> tmp;
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz, &radius,
                  &mass, &inertia}) {
    permute_one(*v, order, tmp);
  }
  std::vector<std::int32_t> tmp_mat;
  permute_one(material, order, tmp_mat);
  std::vector<std::uint64_t> tmp_id;
  permute_one(id, order, tmp_id);
}

std::size_t ParticleData::bytes() const {
  std::size_t b = 0;
  for (const auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz,
                        &radius, &mass, &inertia}) {
    b += cap(*v);
  }
  return b + cap(material) + cap(id);
}

}  // namespace sagmill::dem
