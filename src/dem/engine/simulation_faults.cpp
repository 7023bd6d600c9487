// The messages of a run that cannot go on: which particle, where, when, and why.
#include <sstream>

#include "dem/engine/simulation_impl.hpp"

namespace sagmill::dem {

std::string detail::fmt(const Vec3& v) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return s.str();
}

std::string detail::fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

using detail::fmt;

void Simulation::Impl::non_finite_fault(std::size_t chunk, std::size_t i, const Vec3& v,
                                        const Vec3& w) {
  if (!faults_[chunk].what.empty()) return;
  faults_[chunk].what = "DEM unstable: " + where_when(i) + " has a non-finite state (velocity " +
                        fmt(v) + " m/s, angular velocity " + fmt(w) + " rad/s)";
}

std::string Simulation::Impl::where_when(std::size_t i) const {
  // The packed copy is current inside a step, when the SoA arrays may not be.
  const Vec3 at = i < kpos_.size() ? Vec3{kpos_[i].x, kpos_[i].y, kpos_[i].z} : p_.position(i);
  return "particle id " + std::to_string(p_.id[i]) + " at " + fmt(at) + " m, time " + fmt(time_) +
         " s (step " + std::to_string(step_) + ")";
}

std::string Simulation::Impl::overlap_fault(std::size_t i, const std::string& other, double overlap,
                                            double radius) const {
  return "DEM unstable: " + where_when(i) + ": overlap " + fmt(overlap) + " m with " + other +
         " is " + fmt(100.0 * overlap / radius) + " % of the radius " + fmt(radius) + " m (limit " +
         fmt(100.0 * settings_.max_overlap_fraction) + " %); the time step " + fmt(dt_) +
         " s may be too large for this impact speed, or particles were placed overlapping";
}

}  // namespace sagmill::dem
