#include "sagmill/control/mill_inertia.hpp"

#include <cmath>
#include <sstream>

#include "sagmill/io/error.hpp"

namespace sagmill::control {

namespace {

std::string num(double v, int precision = 4) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

void require_positive(const std::string& where, const char* key, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw InputError(where + "." + key + " = " + num(v, 10) +
                     " is not allowed; it must be a finite number > 0");
  }
}

}  // namespace

void MillConstruction::validate(const dem::DrumParameters& drum, const std::string& where) const {
  require_positive(where, "shell_thickness_m", shell_thickness_m);
  require_positive(where, "shell_density_kg_m3", shell_density_kg_m3);
  require_positive(where, "liner_thickness_m", liner_thickness_m);
  require_positive(where, "liner_density_kg_m3", liner_density_kg_m3);
  require_positive(where, "lifter_density_kg_m3", lifter_density_kg_m3);
  require_positive(where, "end_wall_thickness_m", end_wall_thickness_m);
  require_positive(where, "end_wall_density_kg_m3", end_wall_density_kg_m3);
  const double r_out = 0.5 * drum.diameter_m + liner_thickness_m + shell_thickness_m;
  if (!(end_wall_opening_radius_m >= 0.0) || !(end_wall_opening_radius_m < r_out)) {
    throw InputError(where + ".end_wall_opening_radius_m = " + num(end_wall_opening_radius_m, 10) +
                     " is not allowed; it must lie in [0, " + num(r_out, 10) +
                     ") m (the shell's outer radius)");
  }
}

double annulus_inertia(double mass_kg, double r_in_m, double r_out_m) {
  return 0.5 * mass_kg * (r_in_m * r_in_m + r_out_m * r_out_m);
}

namespace {

// Signed moments of a polygon (positive for counter-clockwise): area, first moments
// ∫x dA, ∫y dA and the polar moment ∫(x² + y²) dA about the origin (Green's theorem).
struct Signed {
  double a = 0.0, sx = 0.0, sy = 0.0, j = 0.0;
};

Signed signed_moments(const std::vector<dem::ProfilePoint>& p) {
  Signed m;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& a = p[i];
    const auto& b = p[(i + 1) % n];
    const double c = a.x * b.y - b.x * a.y;
    m.a += 0.5 * c;
    m.sx += c * (a.x + b.x) / 6.0;
    m.sy += c * (a.y + b.y) / 6.0;
    m.j += c * (a.x * a.x + a.x * b.x + b.x * b.x + a.y * a.y + a.y * b.y + b.y * b.y) / 12.0;
  }
  return m;
}

Signed oriented(Signed m) {
  if (m.a < 0.0) {
    m.a = -m.a;
    m.sx = -m.sx;
    m.sy = -m.sy;
    m.j = -m.j;
  }
  return m;
}

SectionMoments finish(const Signed& m) {
  SectionMoments s;
  s.area_m2 = m.a;
  if (m.a > 0.0) {
    s.centroid_x_m = m.sx / m.a;
    s.centroid_y_m = m.sy / m.a;
  }
  s.centroid_radius_m = std::hypot(s.centroid_x_m, s.centroid_y_m);
  s.polar_origin_m4 = m.j;
  s.polar_centroid_m4 = m.j - m.a * s.centroid_radius_m * s.centroid_radius_m;
  return s;
}

}  // namespace

SectionMoments polygon_section(const std::vector<dem::ProfilePoint>& polygon) {
  return finish(oriented(signed_moments(polygon)));
}

SectionMoments lifter_section(const dem::DrumParameters& p) {
  if (p.lifters.count <= 0) return {};
  // The lifter at phase 0 (e_r = +x, e_t = +y), as drum_mesh.hpp draws it: top corners
  // T± = (R − h) e_r ± (w/2) e_t, side faces from T± along d± = cos α e_r ± sin α e_t to
  // the shell |r| = R.
  const double R = 0.5 * p.diameter_m, h = p.lifters.height_m, w = p.lifters.top_width_m;
  const double alpha = p.lifters.face_angle_deg * M_PI / 180.0;
  auto foot = [&](double side) {
    const double tx = R - h, ty = side * 0.5 * w;
    const double dx = std::cos(alpha), dy = side * std::sin(alpha);
    const double td = tx * dx + ty * dy;
    const double s = -td + std::sqrt(td * td - (tx * tx + ty * ty) + R * R);
    return dem::ProfilePoint{tx + s * dx, ty + s * dy};
  };
  const dem::ProfilePoint fm = foot(-1.0), fp = foot(1.0);
  const dem::ProfilePoint tm{R - h, -0.5 * w}, tp{R - h, 0.5 * w};
  const Signed bar = oriented(signed_moments({fm, tm, tp, fp}));
  // The circular segment between the foot chord and the arc: the sector (half-angle b)
  // minus the triangle (origin, feet).
  const double b = std::atan2(fp.y, fp.x);
  const Signed tri = oriented(signed_moments({{0.0, 0.0}, fm, fp}));
  Signed sector;
  sector.a = R * R * b;                             // R² (2b) / 2
  sector.sx = 2.0 / 3.0 * R * R * R * std::sin(b);  // ∫ x dA = (2/3) R³ sin b
  sector.sy = 0.0;                                  // symmetric about the x axis
  sector.j = 0.5 * R * R * R * R * b;               // R⁴ (2b) / 4
  Signed all;
  all.a = bar.a + sector.a - tri.a;
  all.sx = bar.sx + sector.sx - tri.sx;
  all.sy = bar.sy + sector.sy - tri.sy;
  all.j = bar.j + sector.j - tri.j;
  return finish(all);
}

MillInertia mill_inertia(const dem::DrumParameters& drum, const MillConstruction& c,
                         const ChargeInertia* charge, const Gear& gear, double rotor_kg_m2) {
  c.validate(drum, "mill");
  gear.validate("mill");
  if (!(rotor_kg_m2 >= 0.0) || !std::isfinite(rotor_kg_m2))
    throw InputError("the rotor inertia must be a finite number >= 0");
  const double R = 0.5 * drum.diameter_m, L = drum.length_m;
  const double r_liner = R + c.liner_thickness_m, r_shell = r_liner + c.shell_thickness_m;
  MillInertia out;
  out.gear = gear;
  out.rotor_kg_m2 = rotor_kg_m2;
  auto add = [&](std::string name, std::size_t count, double mass, double inertia,
                 std::string model) {
    InertiaPart part;
    part.name = std::move(name);
    part.count = count;
    part.mass_kg = mass;
    part.mill_kg_m2 = inertia;
    part.motor_kg_m2 = gear.motor_inertia(inertia);
    part.radius_of_gyration_m = mass > 0.0 ? std::sqrt(inertia / mass) : 0.0;
    part.model = std::move(model);
    out.parts.push_back(part);
  };
  auto cylinder = [&](double rho, double ri, double ro) {
    return rho * M_PI * (ro * ro - ri * ri) * L;
  };
  const double m_shell = cylinder(c.shell_density_kg_m3, r_liner, r_shell);
  add("shell", 1, m_shell, annulus_inertia(m_shell, r_liner, r_shell),
      "thick cylinder m (r_i² + r_o²)/2, r " + num(r_liner) + "–" + num(r_shell) + " m, L " +
          num(L) + " m");
  const double m_liner = cylinder(c.liner_density_kg_m3, R, r_liner);
  add("liner", 1, m_liner, annulus_inertia(m_liner, R, r_liner),
      "thick cylinder m (r_i² + r_o²)/2, r " + num(R) + "–" + num(r_liner) + " m");
  if (drum.lifters.count > 0) {
    const SectionMoments s = lifter_section(drum);
    const double m_one = c.lifter_density_kg_m3 * s.area_m2 * L;
    const double own = c.lifter_density_kg_m3 * L * s.polar_centroid_m4;
    const double one = parallel_axis(own, m_one, s.centroid_radius_m);
    const auto n = static_cast<std::size_t>(drum.lifters.count);
    add("lifters", n, m_one * n, one * n,
        "bars m (J_c/A + r_c²): A " + num(s.area_m2) + " m², r_c " + num(s.centroid_radius_m) +
            " m, own " + num(own) + " kg m² each");
  }
  const double ri = c.end_wall_opening_radius_m;
  const double m_end =
      c.end_wall_density_kg_m3 * M_PI * (r_shell * r_shell - ri * ri) * c.end_wall_thickness_m;
  add("end walls", 2, 2.0 * m_end, 2.0 * annulus_inertia(m_end, ri, r_shell),
      std::string(ri > 0.0 ? "annuli" : "discs") + " m (r_i² + r_o²)/2, r " + num(ri) + "–" +
          num(r_shell) + " m, " + num(c.end_wall_thickness_m) + " m thick");
  if (charge) {
    add("charge", charge->particles, charge->mass_kg, charge->inertia_kg_m2,
        "rigid body Σ m r² + Σ 2/5 m a² of the settled fill (" + charge->source + ")");
  }
  for (const auto& p : out.parts)
    out.mill_kg_m2 += p.mill_kg_m2;
  out.motor_kg_m2 = rotor_kg_m2 + gear.motor_inertia(out.mill_kg_m2);
  return out;
}

}  // namespace sagmill::control
