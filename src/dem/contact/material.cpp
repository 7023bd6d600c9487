#include "sagmill/dem/contact/material.hpp"

#include <cmath>
#include <sstream>

#include "sagmill/io/config.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

void validate_material(const Material& m) {
  const std::string who = "material '" + m.name + "': ";
  if (m.name.empty()) throw InputError("material: a name is required");
  if (!std::isfinite(m.density) || m.density <= 0.0) {
    throw InputError(who + "density must be a positive finite number (kg/m^3), got " +
                     num(m.density));
  }
  if (!std::isfinite(m.shear_modulus) || m.shear_modulus <= 0.0) {
    throw InputError(who + "shear modulus must be a positive finite number (Pa), got " +
                     num(m.shear_modulus));
  }
  if (!std::isfinite(m.poisson) || m.poisson <= -1.0 || m.poisson >= 0.5) {
    throw InputError(who + "Poisson's ratio must lie in (-1, 0.5), got " + num(m.poisson));
  }
}

void validate_interaction(const Interaction& i, const std::string& context) {
  const std::string who = "interaction " + context + ": ";
  if (!std::isfinite(i.restitution) || i.restitution <= 0.0 || i.restitution > 1.0) {
    throw InputError(who + "coefficient of restitution must lie in (0, 1], got " +
                     num(i.restitution));
  }
  if (!std::isfinite(i.sliding_friction) || i.sliding_friction < 0.0) {
    throw InputError(who + "sliding friction must be >= 0, got " + num(i.sliding_friction));
  }
  if (!std::isfinite(i.rolling_friction) || i.rolling_friction < 0.0) {
    throw InputError(who + "rolling friction must be >= 0, got " + num(i.rolling_friction));
  }
  if (!std::isfinite(i.rolling_damping) || i.rolling_damping < 0.0) {
    throw InputError(who + "rolling damping must be >= 0, got " + num(i.rolling_damping));
  }
}

int MaterialTable::add(const Material& m) {
  validate_material(m);
  for (const auto& existing : materials_) {
    if (existing.name == m.name) throw InputError("material '" + m.name + "' is defined twice");
  }
  // Grow the upper-triangle pair table, keeping the pairs already given.
  const std::size_t n = materials_.size();
  std::vector<std::optional<Interaction>> grown((n + 1) * (n + 2) / 2);
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a; b < n; ++b) {
      grown[a * (n + 1) - a * (a + 1) / 2 + b] =
          pairs_[slot(static_cast<int>(a), static_cast<int>(b))];
    }
  }
  materials_.push_back(m);
  pairs_ = std::move(grown);
  return static_cast<int>(n);
}

std::size_t MaterialTable::slot(int a, int b) const {
  if (a > b) std::swap(a, b);
  const auto n = materials_.size();
  const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
  return ua * n - ua * (ua + 1) / 2 + ub;
}

const Material& MaterialTable::operator[](int id) const {
  if (id < 0 || static_cast<std::size_t>(id) >= materials_.size()) {
    throw InputError("material id " + std::to_string(id) + " is not defined (" +
                     std::to_string(materials_.size()) + " materials)");
  }
  return materials_[static_cast<std::size_t>(id)];
}

int MaterialTable::id(const std::string& name) const {
  std::string known;
  for (std::size_t i = 0; i < materials_.size(); ++i) {
    if (materials_[i].name == name) return static_cast<int>(i);
    known += (known.empty() ? "" : ", ") + materials_[i].name;
  }
  throw InputError("unknown material '" + name + "' (defined: " + (known.empty() ? "none" : known) +
                   ")");
}

void MaterialTable::set_interaction(int a, int b, const Interaction& i) {
  validate_interaction(i, "'" + (*this)[a].name + "'-'" + (*this)[b].name + "'");
  pairs_[slot(a, b)] = i;
}

void MaterialTable::set_interaction(const std::string& a, const std::string& b,
                                    const Interaction& i) {
  set_interaction(id(a), id(b), i);
}

bool MaterialTable::has_interaction(int a, int b) const {
  (void)(*this)[a];
  (void)(*this)[b];
  return pairs_[slot(a, b)].has_value();
}

Interaction MaterialTable::interaction(int a, int b) const {
  if (has_interaction(a, b)) return *pairs_[slot(a, b)];
  const auto& ia = pairs_[slot(a, a)];
  const auto& ib = pairs_[slot(b, b)];
  if (!ia || !ib) {
    throw InputError("interaction '" + (*this)[a].name + "'-'" + (*this)[b].name +
                     "' is not given, and it cannot be mixed because the self interaction of '" +
                     (!ia ? (*this)[a].name : (*this)[b].name) + "' is not given either");
  }
  Interaction m;
  m.restitution = std::sqrt(ia->restitution * ib->restitution);
  m.sliding_friction = std::sqrt(ia->sliding_friction * ib->sliding_friction);
  m.rolling_friction = std::sqrt(ia->rolling_friction * ib->rolling_friction);
  m.rolling_damping = std::sqrt(ia->rolling_damping * ib->rolling_damping);
  return m;
}

MaterialTable read_materials(const io::ConfigSection& root) {
  MaterialTable table;
  for (const auto& s : root.section_array("material")) {
    Material m;
    m.name = s.get_string("name", "");
    if (m.name.empty()) throw InputError(s.where("name") + ": a material needs a name");
    m.density = s.require_double("density_kg_m3", io::Range::positive());
    m.shear_modulus = s.require_double("shear_modulus_pa", io::Range::positive());
    m.poisson = s.require_double("poisson", {-1.0, 0.5, true, true});
    table.add(m);
  }
  for (const auto& s : root.section_array("interaction")) {
    const std::string a = s.get_string("a", "");
    const std::string b = s.get_string("b", "");
    if (a.empty() || b.empty()) {
      throw InputError(s.where("a") + ": an interaction needs materials 'a' and 'b'");
    }
    Interaction i;
    i.restitution = s.require_double("restitution", {0.0, 1.0, true, false});
    i.sliding_friction = s.require_double("sliding_friction", io::Range::non_negative());
    i.rolling_friction = s.get_double("rolling_friction", 0.0, io::Range::non_negative());
    i.rolling_damping = s.get_double("rolling_damping", 0.3, io::Range::non_negative());
    table.set_interaction(a, b, i);
  }
  return table;
}

MaterialTable load_materials(const std::filesystem::path& path) {
  const auto config = io::Config::load_file(path);
  auto table = read_materials(config.root());
  config.reject_unknown_keys();
  return table;
}

}  // namespace sagmill::dem
