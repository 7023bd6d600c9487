// Measurements of the current state: energies and momentum (sums in a fixed chunk order,
// the same bits for any thread count), contact counts, memory, recorded impacts.
#include "dem/engine/simulation_impl.hpp"

namespace sagmill::dem {

using detail::deterministic_sum;

double Simulation::translational_kinetic_energy() const {
  const ParticleData& p = impl_->current_particles("translational_kinetic_energy()");
  return deterministic_sum(p.size(),
                           [&](std::size_t i) { return 0.5 * p.mass[i] * norm2(p.velocity(i)); });
}

double Simulation::rotational_kinetic_energy() const {
  const ParticleData& p = impl_->current_particles("rotational_kinetic_energy()");
  return deterministic_sum(
      p.size(), [&](std::size_t i) { return 0.5 * p.inertia[i] * norm2(p.angular_velocity(i)); });
}

Vec3 Simulation::linear_momentum() const {
  const ParticleData& p = impl_->current_particles("linear_momentum()");
  const std::size_t n = p.size();
  return {deterministic_sum(n, [&](std::size_t i) { return p.mass[i] * p.vx[i]; }),
          deterministic_sum(n, [&](std::size_t i) { return p.mass[i] * p.vy[i]; }),
          deterministic_sum(n, [&](std::size_t i) { return p.mass[i] * p.vz[i]; })};
}

double Simulation::Impl::potential_energy() const {
  if (model_.material_count() != materials_.size()) return 0.0;  // not initialised
  const Vec3 g = settings_.gravity;
  const std::uint32_t* off = nl_.offsets().data();
  const std::uint32_t* nbr = nl_.neighbors().data();
  return deterministic_sum(p_.size(), [&](std::size_t i) {
    const Vec3 xi = p_.position(i);
    double u = -p_.mass[i] * dot(g, xi);
    const double ri = p_.radius[i];
    const int mi = p_.material[i];
    for (std::uint32_t s = off[i]; s < off[i + 1]; ++s) {
      const std::uint32_t j = nbr[s];
      const double cut = ri + p_.radius[j];
      Vec3 d = xi - p_.position(j);
      if (settings_.periodic_z.enabled) d.z = settings_.periodic_z.image(d.z);
      const double r = norm(d);
      if (r < cut) {
        u += HertzNormal::energy(model_.pair(mi, p_.material[j]).e_star, ri * p_.radius[j] / cut,
                                 cut - r);
      }
    }
    thread_local std::vector<WallContact> contacts;
    for (const auto& w : walls_) {
      contacts.clear();
      w->find_contacts(i, xi, ri, contacts);
      for (const auto& c : contacts) {
        u += HertzNormal::energy(model_.pair(mi, w->material()).e_star, ri, c.overlap);
      }
    }
    return u;
  });
}

std::size_t Simulation::Impl::memory_bytes() const {
  auto cap = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  std::size_t b = p_.bytes() + nl_.bytes() + cap(kpos_) + cap(kdyn_) + cap(index_of_id_) +
                  cap(order_) + cap(deferred_sums_) + cap(wall_offsets_) + cap(wall_entries_) +
                  cap(wall_count_) + cap(wall_reach_);
  for (const auto& c : wall_chunk_out_)
    b += cap(c);
  return b;
}

void Simulation::Impl::particle_pair_contact_counts(std::vector<std::uint32_t>& out) const {
  const std::size_t n = p_.size();
  out.assign(n, 0);
  const auto& offsets = nl_.offsets();
  if (offsets.size() == n + 1) {
    const auto& neighbors = nl_.neighbors();
    const auto& touching = nl_.touching();
    for (std::size_t i = 0; i < n; ++i) {
      for (std::uint32_t s = offsets[i]; s < offsets[i + 1]; ++s) {
        if (touching[s]) ++out[i], ++out[neighbors[s]];
      }
    }
  }
}

void Simulation::Impl::particle_contact_counts(std::vector<std::uint32_t>& out) const {
  particle_pair_contact_counts(out);
  const std::size_t n = p_.size();
  if (wall_offsets_.size() == n + 1) {
    for (std::size_t i = 0; i < n; ++i)
      out[i] += wall_offsets_[i + 1] - wall_offsets_[i];
  }
}

void Simulation::take_impacts(std::vector<ImpactEvent>& out) {
  out.clear();
  for (auto& chunk : impl_->impacts_) {
    out.insert(out.end(), chunk.begin(), chunk.end());
    chunk.clear();
  }
}

}  // namespace sagmill::dem
