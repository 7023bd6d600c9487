#pragma once
// The mill's moment of inertia about its axis, computed from its parts, and referred to
// the motor shaft through the gear (J_motor = J_rotor + J_mill / n²):
//
//   shell      a thick cylinder, r from R + t_liner to R + t_liner + t_shell:  m (r_i² + r_o²)/2
//   liner      a thick cylinder from the liner surface R to R + t_liner (the plates the
//              lifters stand on)
//   lifters    N bars along the drum, each of the cross-section the DEM's drum generator
//              makes (dem::DrumParameters: trapezoid plus the circular segment beyond its
//              foot chord): m (J_c / A + r_c²), its own polar moment about its centroid plus
//              the parallel-axis term at its centroid radius r_c
//   end walls  two annuli (discs when the opening radius is 0) from the feed/discharge
//              opening to the shell's outer radius:                       m (r_i² + r_o²)/2
//   charge     the DEM's fill as a rigid body: Σ m_i r_i² + Σ 2/5 m_i a_i² over the settled
//              particles (dem::axial_inertia), × the slice's full_drum_factor
//
// R and L are the drum's (the liner surface between the lifters, the length between the end
// walls); thicknesses and densities are the mill's construction, which the DEM does not
// know. docs/control.md says why the charge is taken as a rigid body at rest.
#include <cstddef>
#include <string>
#include <vector>

#include "sagmill/control/gear.hpp"
#include "sagmill/dem/drum/drum_mesh.hpp"

namespace sagmill::sweep {
struct SweepConfig;
}

namespace sagmill::control {

/// What the DEM does not know about the mill: its steel.
struct MillConstruction {
  double shell_thickness_m = 0.06;
  double shell_density_kg_m3 = 7850.0;
  double liner_thickness_m = 0.075;  ///< under the lifters, between R and the shell
  double liner_density_kg_m3 = 7800.0;
  double lifter_density_kg_m3 = 7800.0;
  double end_wall_thickness_m = 0.1;  ///< each head with its liner
  double end_wall_density_kg_m3 = 7850.0;
  double end_wall_opening_radius_m = 0.5;  ///< the trunnion opening (0: a solid disc)
  /// InputError naming `where` for a non-positive thickness or density, or an opening
  /// not smaller than the shell's outer radius.
  void validate(const dem::DrumParameters& drum, const std::string& where) const;
};

/// The charge's inertia from a DEM fill (or given).
struct ChargeInertia {
  double mass_kg = 0.0;                  ///< of the full drum
  double inertia_kg_m2 = 0.0;            ///< of the full drum, about the axis
  double radius_of_gyration_m = 0.0;     ///< √(I / m)
  double centre_of_mass_radius_m = 0.0;  ///< the bed's centre of mass from the axis
  std::size_t particles = 0;             ///< simulated (of the slice, for a slice)
  double full_drum_factor = 1.0;
  double fill_time_s = 0.0;  ///< simulated time of the fill (insertion and settling)
  std::string source;        ///< what filled it
};

struct InertiaPart {
  std::string name;
  std::size_t count = 1;  ///< identical pieces (lifters, end walls)
  double mass_kg = 0.0;   ///< of all the pieces
  double radius_of_gyration_m = 0.0;
  double mill_kg_m2 = 0.0;   ///< about the mill axis, all the pieces
  double motor_kg_m2 = 0.0;  ///< referred to the motor shaft (/ n²)
  std::string model;         ///< the closed form used, with its radii
};

struct MillInertia {
  std::vector<InertiaPart> parts;  ///< shell, liner, lifters, end walls, charge
  double mill_kg_m2 = 0.0;         ///< Σ parts about the mill axis
  double rotor_kg_m2 = 0.0;        ///< the motor's rotor
  double motor_kg_m2 = 0.0;        ///< rotor + mill / n²: the J of the motor's equation
  Gear gear;
};

/// m r² (a thin ring or shell).
inline double ring_inertia(double mass_kg, double radius_m) {
  return mass_kg * radius_m * radius_m;
}
/// m (r_i² + r_o²) / 2: a thick cylinder, an annulus, a solid disc (r_i = 0: m R²/2).
double annulus_inertia(double mass_kg, double r_in_m, double r_out_m);
/// I_c + m d²: a body's own moment about its centroid moved to an axis d away.
inline double parallel_axis(double own_kg_m2, double mass_kg, double distance_m) {
  return own_kg_m2 + mass_kg * distance_m * distance_m;
}

/// Area moments of a plane section about the drum axis (the origin).
struct SectionMoments {
  double area_m2 = 0.0;
  double centroid_x_m = 0.0, centroid_y_m = 0.0;
  double centroid_radius_m = 0.0;
  double polar_origin_m4 = 0.0;    ///< ∫ r² dA about the origin
  double polar_centroid_m4 = 0.0;  ///< ∫ |r − r_c|² dA about the centroid
};
/// A simple polygon (either orientation).
SectionMoments polygon_section(const std::vector<dem::ProfilePoint>& polygon);
/// One lifter of the drum (at phase 0): its bar and the circular segment between its foot
/// chord and the shell arc, exactly (no shell polygon). Zero for a drum without lifters.
SectionMoments lifter_section(const dem::DrumParameters& drum);

/// The breakdown: `charge` may be null (no charge part).
MillInertia mill_inertia(const dem::DrumParameters& drum, const MillConstruction& construction,
                         const ChargeInertia* charge, const Gear& gear, double rotor_kg_m2);

/// Fills the drum of `sweep`'s case (size_mm, number) as the sweep does (its base sag_dem
/// config, the case's seed; a slice as configured), settles it at rest and takes the
/// particles' inertia about the axis × full_drum_factor. InputError when the case is not
/// in the sweep's plan (naming the cases it has). Runs the DEM on the caller's OpenMP
/// threads (a few seconds for the shipped 1,250-particle slice).
ChargeInertia charge_inertia_from_fill(const sweep::SweepConfig& sweep, double size_mm,
                                       double number);

}  // namespace sagmill::control
