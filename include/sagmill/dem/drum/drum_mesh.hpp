#pragma once
// The mill drum as a closed triangle mesh in its own frame: axis z, shell of diameter D from
// z = 0 to z = L, trapezoidal lifter bars along the full length, flat end walls; every
// normal points into the interior (where the charge is). See docs/drum.md for the lifter
// geometry sketch.
//
// Lifter j sits at angle φ_j = phase + 2πj/N. With e_r = (cos φ, sin φ), e_t = ẑ × e_r:
//   top corners  T± = (R − h) e_r ± (w/2) e_t          (h = height at the lifter centre,
//                                                         w = top width, flat top face)
//   side faces   from T± along d± = cos α e_r ± sin α e_t to the shell |r| = R
//                (α = face angle from the lifter's centre line; α = 0: parallel bar)
// The shell between lifters is the inscribed polygon of `shell_segments` per turn.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "sagmill/dem/drum/triangle_mesh.hpp"

namespace sagmill::io {
class ConfigSection;
}

namespace sagmill::dem {

struct LifterParameters {
  int count = 24;                ///< number of lifter bars (0: plain shell)
  double height_m = 0.15;        ///< radial height at the lifter centre line
  double top_width_m = 0.15;     ///< width of the flat top face
  double face_angle_deg = 20.0;  ///< side-face angle from the lifter centre line
  double phase_deg = 0.0;        ///< angle of lifter 0 from +x
};

/// The longest drum accepted (m): a guard against a mistyped length, not a mill's size.
inline constexpr double kDrumMaxLength_m = 1000.0;

struct DrumParameters {
  double diameter_m = 6.0;   ///< inner shell diameter (liner surface between lifters)
  double length_m = 4.0;     ///< inner length between the end walls
  int shell_segments = 240;  ///< polygon segments per full turn for the shell
  int axial_segments = 16;   ///< divisions along z (keeps triangles compact for the BVH)
  bool end_walls = true;     ///< closed drum (false: open tube, not watertight)
  /// Open tube only: the shell runs from −overhang to L + overhang, so that spheres of an
  /// axially periodic slice [0, L] never reach its rim (use ≥ largest radius + skin).
  double axial_overhang_m = 0.0;
  LifterParameters lifters;

  /// Reads [drum] and [drum.lifters] (keys: diameter_m, length_m, shell_segments,
  /// axial_segments, end_walls, axial_overhang_m; count, height_m, top_width_m,
  /// face_angle_deg, phase_deg),
  /// defaults as above, then validate().
  static DrumParameters from_config(const io::ConfigSection& drum);
  /// InputError (naming `source`) when the lifters do not fit: height ≥ R/2, top wider than
  /// the spacing, neighbouring lifter feet overlapping, non-positive sizes, …
  void validate(std::string_view source = "drum") const;
};

/// A 2-D point of the drum's cross-section.
struct ProfilePoint {
  double x = 0.0;
  double y = 0.0;
};

/// Lifter cross-section measures derived from the parameters (exact, not from the mesh).
struct LifterShape {
  double foot_half_angle_rad = 0.0;  ///< angular half-width of the lifter's base on the shell
  double base_width_m = 0.0;         ///< chord between the two feet
  double area_m2 = 0.0;              ///< cross-section area between the shell arc and the bar
};
LifterShape lifter_shape(const DrumParameters& p);

/// The closed cross-section polygon of the drum interior, counter-clockwise.
std::vector<ProfilePoint> drum_profile(const DrumParameters& p);
/// Shoelace area of drum_profile() (the mesh's exact cross-section).
double profile_area(const std::vector<ProfilePoint>& profile);

/// The analytic interior cross-section: π R² − N · lifter area (circle, not polygon).
double drum_cross_section_area(const DrumParameters& p);
/// π R² L − N · lifter area · L: the volume the charge can occupy.
double drum_volume(const DrumParameters& p);

/// The drum mesh (validated: closed when end walls are on, consistent inward normals).
TriangleMesh generate_drum_mesh(const DrumParameters& p);

/// Filling of a drum by `count` spheres of diameter `diameter_m`.
struct ChargeFill {
  double solid_volume_m3 = 0.0;  ///< count · π d³ / 6
  double bulk_volume_m3 = 0.0;   ///< solid / packing
  double solid_fraction = 0.0;   ///< of the drum volume
  double bulk_fraction = 0.0;
};
ChargeFill charge_fill(double count, double diameter_m, double drum_volume_m3,
                       double packing_fraction = 0.6);

/// The drum mesh a config asks for: [drum.mesh] with `file` imports that file (see
/// mesh_io.hpp; a relative path is taken from `base_dir`), otherwise the generator reads
/// [drum] and [drum.lifters].
TriangleMesh load_drum_mesh(const io::ConfigSection& drum, const std::filesystem::path& base_dir);

}  // namespace sagmill::dem
