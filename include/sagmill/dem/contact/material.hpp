#pragma once
// Materials (bulk properties of a solid) and interactions (properties of a pair of
// surfaces in contact), with the mixing rule used when a pair is not given.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace sagmill::io {
class ConfigSection;
}

namespace sagmill::dem {

/// A solid's bulk properties, SI units.
struct Material {
  std::string name;
  double density = 0.0;        ///< kg/m^3
  double shear_modulus = 0.0;  ///< G, Pa
  double poisson = 0.0;        ///< ν, in (-1, 0.5)

  /// E = 2 G (1 + ν).
  double youngs_modulus() const { return 2.0 * shear_modulus * (1.0 + poisson); }
};

/// Properties of a contact between two materials.
struct Interaction {
  double restitution = 0.5;       ///< e in (0, 1]
  double sliding_friction = 0.5;  ///< Coulomb μ_s >= 0
  double rolling_friction = 0.0;  ///< μ_r >= 0 (dimensionless, times R* gives a lever arm)
  double rolling_damping = 0.3;   ///< EPSD viscous ratio η_r >= 0 (Ai et al. 2011)
};

/// InputError naming `context` when a material property is out of its physical range.
void validate_material(const Material& m);
/// InputError naming `context` (e.g. the pair) when an interaction value is out of range.
void validate_interaction(const Interaction& i, const std::string& context);

/// The engine's material table: materials are numbered in the order they are added.
///
/// Mixing rule, for a pair (a, b) that was not given explicitly: each of restitution,
/// sliding friction, rolling friction and rolling damping is the geometric mean of the
/// (a, a) and (b, b) values, as LAMMPS GRANULAR mixes its damping and friction
/// coefficients. Moduli never need a rule: the contact law combines them (E*, G*).
class MaterialTable {
 public:
  /// Adds a validated material; returns its id. InputError for a duplicate name.
  int add(const Material& m);
  /// Sets the interaction of the (unordered) pair (a, b), validated.
  void set_interaction(int a, int b, const Interaction& i);
  void set_interaction(const std::string& a, const std::string& b, const Interaction& i);

  std::size_t size() const { return materials_.size(); }
  const Material& operator[](int id) const;
  /// Id of a material by name; InputError listing the known names when absent.
  int id(const std::string& name) const;
  bool has_interaction(int a, int b) const;
  /// The explicit interaction of (a, b), else the mixed one; InputError when neither
  /// the pair nor both self pairs are given.
  Interaction interaction(int a, int b) const;

 private:
  std::size_t slot(int a, int b) const;
  std::vector<Material> materials_;
  std::vector<std::optional<Interaction>> pairs_;  // upper triangle, row-major, a <= b
};

/// Reads `[[material]]` (name, density_kg_m3, shear_modulus_pa, poisson) and
/// `[[interaction]]` (a, b, restitution, sliding_friction, rolling_friction,
/// rolling_damping) tables from a config section.
MaterialTable read_materials(const io::ConfigSection& root);
/// Loads a materials TOML file (see data/materials/paper-table1.toml), rejecting unknown
/// keys.
MaterialTable load_materials(const std::filesystem::path& path);

}  // namespace sagmill::dem
