#include "sagmill/dem/drum/drum_mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sagmill/dem/drum/mesh_io.hpp"
#include "sagmill/io/config.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {

namespace {

constexpr double kPi = 3.14159265358979323846;

double deg(double d) {
  return d * kPi / 180.0;
}

struct LifterPoints {
  ProfilePoint foot_minus, top_minus, top_plus, foot_plus;
  double foot_half_angle = 0.0;
};

// Corners of one lifter centred on angle phi (see drum_mesh.hpp).
LifterPoints lifter_points(const DrumParameters& p, double phi) {
  const double R = 0.5 * p.diameter_m;
  const double h = p.lifters.height_m;
  const double hw = 0.5 * p.lifters.top_width_m;
  const double a = deg(p.lifters.face_angle_deg);
  // Local frame: u along e_r, v along e_t. Top corner (R − h, ±hw), direction (cos a, ±sin a).
  const double tu = R - h;
  const double tv = hw;
  const double du = std::cos(a);
  const double dv = std::sin(a);
  const double td = tu * du + tv * dv;
  const double t = -td + std::sqrt(td * td - (tu * tu + tv * tv) + R * R);
  const double fu = tu + t * du;
  const double fv = tv + t * dv;
  const double c = std::cos(phi);
  const double s = std::sin(phi);
  auto world = [&](double u, double v) { return ProfilePoint{u * c - v * s, u * s + v * c}; };
  LifterPoints lp;
  lp.foot_minus = world(fu, -fv);
  lp.top_minus = world(tu, -tv);
  lp.top_plus = world(tu, tv);
  lp.foot_plus = world(fu, fv);
  lp.foot_half_angle = std::atan2(fv, fu);
  return lp;
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

double cross2(const ProfilePoint& o, const ProfilePoint& a, const ProfilePoint& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Ear clipping of a simple counter-clockwise polygon; triangles as index triples (CCW).
std::vector<std::array<std::uint32_t, 3>> ear_clip(const std::vector<ProfilePoint>& poly) {
  std::vector<std::uint32_t> idx(poly.size());
  for (std::size_t i = 0; i < idx.size(); ++i)
    idx[i] = static_cast<std::uint32_t>(i);
  std::vector<std::array<std::uint32_t, 3>> out;
  std::size_t guard = 0;
  std::size_t i = 0;
  while (idx.size() > 3) {
    const std::size_t n = idx.size();
    const std::uint32_t a = idx[(i + n - 1) % n];
    const std::uint32_t b = idx[i % n];
    const std::uint32_t c = idx[(i + 1) % n];
    bool ear = cross2(poly[a], poly[b], poly[c]) > 0.0;
    for (std::size_t k = 0; ear && k < n; ++k) {
      const std::uint32_t q = idx[k];
      if (q == a || q == b || q == c) continue;
      if (cross2(poly[a], poly[b], poly[q]) >= 0.0 && cross2(poly[b], poly[c], poly[q]) >= 0.0 &&
          cross2(poly[c], poly[a], poly[q]) >= 0.0) {
        ear = false;
      }
    }
    if (ear) {
      out.push_back({a, b, c});
      idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(i % n));
      guard = 0;
    } else {
      ++i;
      if (++guard > 2 * n)
        throw std::logic_error("drum end wall: polygon could not be triangulated");
    }
    if (i >= idx.size()) i = 0;
  }
  out.push_back({idx[0], idx[1], idx[2]});
  return out;
}

}  // namespace

DrumParameters DrumParameters::from_config(const io::ConfigSection& drum) {
  DrumParameters p;
  p.diameter_m = drum.get_double("diameter_m", p.diameter_m, {0.0, 100.0, true, false});
  // A drum longer than any mill (up to 1 km) is allowed: the scale benchmarks lengthen the
  // default drum in proportion to the particle count (scripts/bench/scale_study.sh).
  p.length_m = drum.get_double("length_m", p.length_m, {0.0, kDrumMaxLength_m, true, false});
  p.shell_segments = static_cast<int>(drum.get_int("shell_segments", p.shell_segments, 8, 100000));
  p.axial_segments = static_cast<int>(drum.get_int("axial_segments", p.axial_segments, 1, 10000));
  p.end_walls = drum.get_bool("end_walls", p.end_walls);
  p.axial_overhang_m =
      drum.get_double("axial_overhang_m", p.axial_overhang_m, io::Range::closed(0.0, 10.0));
  const io::ConfigSection l = drum.section("lifters");
  p.lifters.count = static_cast<int>(l.get_int("count", p.lifters.count, 0, 1000));
  p.lifters.height_m = l.get_double("height_m", p.lifters.height_m, io::Range::positive());
  p.lifters.top_width_m = l.get_double("top_width_m", p.lifters.top_width_m, io::Range::positive());
  p.lifters.face_angle_deg =
      l.get_double("face_angle_deg", p.lifters.face_angle_deg, io::Range::closed(0.0, 75.0));
  p.lifters.phase_deg =
      l.get_double("phase_deg", p.lifters.phase_deg, io::Range::closed(-360.0, 360.0));
  p.validate(drum.source() + ": [" + drum.path() + "]");
  return p;
}

void DrumParameters::validate(std::string_view source) const {
  const std::string src(source);
  auto fail = [&](const std::string& what) { throw InputError(src + ": " + what); };
  if (!(diameter_m > 0.0 && diameter_m <= 100.0)) fail("diameter_m must be in (0, 100] m");
  if (!(length_m > 0.0 && length_m <= kDrumMaxLength_m)) {
    std::ostringstream limit;
    limit << kDrumMaxLength_m;  // the limit as the constant says it, not a copy of it
    fail("length_m must be in (0, " + limit.str() + "] m");
  }
  if (shell_segments < 8) fail("shell_segments must be at least 8");
  if (axial_segments < 1) fail("axial_segments must be at least 1");
  if (!(axial_overhang_m >= 0.0 && axial_overhang_m <= 10.0)) {
    fail("axial_overhang_m must be in [0, 10] m");
  }
  if (axial_overhang_m > 0.0 && end_walls) {
    fail("axial_overhang_m is for an open (periodic) drum: set end_walls = false");
  }
  if (lifters.count < 0) fail("lifters.count must not be negative");
  if (lifters.count == 0) return;
  const double R = 0.5 * diameter_m;
  const double h = lifters.height_m;
  const double w = lifters.top_width_m;
  if (!(h > 0.0) || !(w > 0.0)) fail("lifter height_m and top_width_m must be positive");
  if (!(h < 0.5 * R)) {
    fail("lifter height_m = " + num(h) + " m must be less than half the radius (" + num(0.5 * R) +
         " m)");
  }
  if (!(lifters.face_angle_deg >= 0.0 && lifters.face_angle_deg <= 75.0)) {
    fail("lifter face_angle_deg must be in [0, 75] degrees");
  }
  if ((R - h) * (R - h) + 0.25 * w * w >= R * R) fail("lifter top corners lie outside the shell");
  const LifterShape s = lifter_shape(*this);
  const double spacing = 2.0 * kPi / lifters.count;
  if (!(2.0 * s.foot_half_angle_rad < spacing)) {
    fail(std::to_string(lifters.count) + " lifters of base width " + num(s.base_width_m) +
         " m do not fit around a " + num(diameter_m) + " m shell (they overlap; spacing " +
         num(spacing * R) + " m of arc)");
  }
}

LifterShape lifter_shape(const DrumParameters& p) {
  LifterShape s;
  if (p.lifters.count <= 0) return s;
  const double R = 0.5 * p.diameter_m;
  const LifterPoints lp = lifter_points(p, 0.0);
  s.foot_half_angle_rad = lp.foot_half_angle;
  s.base_width_m = 2.0 * R * std::sin(lp.foot_half_angle);
  const std::vector<ProfilePoint> quad{lp.foot_minus, lp.top_minus, lp.top_plus, lp.foot_plus};
  const double beta2 = 2.0 * lp.foot_half_angle;
  // Bar polygon (closed by the feet chord) plus the circular segment beyond the chord.
  s.area_m2 = std::abs(profile_area(quad)) + 0.5 * R * R * (beta2 - std::sin(beta2));
  return s;
}

std::vector<ProfilePoint> drum_profile(const DrumParameters& p) {
  const double R = 0.5 * p.diameter_m;
  const double seg = 2.0 * kPi / p.shell_segments;
  const double phase = deg(p.lifters.phase_deg);
  std::vector<ProfilePoint> out;
  const int n = p.lifters.count;
  if (n == 0) {
    for (int i = 0; i < p.shell_segments; ++i) {
      const double a = phase + seg * i;
      out.push_back({R * std::cos(a), R * std::sin(a)});
    }
    return out;
  }
  const double spacing = 2.0 * kPi / n;
  for (int j = 0; j < n; ++j) {
    const double phi = phase + spacing * j;
    const LifterPoints lp = lifter_points(p, phi);
    out.push_back(lp.foot_minus);
    out.push_back(lp.top_minus);
    out.push_back(lp.top_plus);
    out.push_back(lp.foot_plus);
    const double a0 = phi + lp.foot_half_angle;
    const double arc = spacing - 2.0 * lp.foot_half_angle;
    const int m = std::max(1, static_cast<int>(std::ceil(arc / seg - 1e-9)));
    for (int i = 1; i < m; ++i) {
      const double a = a0 + arc * i / m;
      out.push_back({R * std::cos(a), R * std::sin(a)});
    }
  }
  return out;
}

double profile_area(const std::vector<ProfilePoint>& profile) {
  long double a = 0.0L;
  for (std::size_t i = 0; i < profile.size(); ++i) {
    const ProfilePoint& p = profile[i];
    const ProfilePoint& q = profile[(i + 1) % profile.size()];
    a += static_cast<long double>(p.x) * q.y - static_cast<long double>(q.x) * p.y;
  }
  return static_cast<double>(0.5L * a);
}

double drum_cross_section_area(const DrumParameters& p) {
  const double R = 0.5 * p.diameter_m;
  return kPi * R * R - p.lifters.count * lifter_shape(p).area_m2;
}

double drum_volume(const DrumParameters& p) {
  return drum_cross_section_area(p) * p.length_m;
}

TriangleMesh generate_drum_mesh(const DrumParameters& p) {
  p.validate("drum generator");
  const std::vector<ProfilePoint> prof = drum_profile(p);
  const auto P = static_cast<std::uint32_t>(prof.size());
  const auto nz = static_cast<std::uint32_t>(p.axial_segments);
  std::vector<Vec3> v;
  v.reserve(static_cast<std::size_t>(P) * (nz + 1) + 2);
  const double z0 = -p.axial_overhang_m;
  const double span = p.length_m + 2.0 * p.axial_overhang_m;
  for (std::uint32_t k = 0; k <= nz; ++k) {
    const double z = k == 0 ? z0 : (k == nz ? p.length_m + p.axial_overhang_m : z0 + span * k / nz);
    for (const ProfilePoint& q : prof)
      v.push_back({q.x, q.y, z});
  }
  std::vector<TriangleMesh::Triangle> t;
  auto id = [P](std::uint32_t i, std::uint32_t k) { return k * P + (i % P); };
  for (std::uint32_t k = 0; k < nz; ++k) {
    for (std::uint32_t i = 0; i < P; ++i) {
      // Quad between profile points i, i+1 and rings k, k+1; wound so that the normal
      // ẑ × (p_{i+1} − p_i) points into the interior of the CCW profile.
      const std::uint32_t a = id(i, k), b = id(i + 1, k), c = id(i + 1, k + 1), d = id(i, k + 1);
      t.push_back({a, c, b});
      t.push_back({a, d, c});
    }
  }
  if (p.end_walls) {
    bool star = true;  // polar angle strictly increasing → fan from the axis
    for (std::uint32_t i = 0; i < P; ++i) {
      star = star && cross2({0.0, 0.0}, prof[i], prof[(i + 1) % P]) > 0.0;
    }
    if (star) {
      const auto c0 = static_cast<std::uint32_t>(v.size());
      v.push_back({0.0, 0.0, 0.0});
      const auto c1 = static_cast<std::uint32_t>(v.size());
      v.push_back({0.0, 0.0, p.length_m});
      for (std::uint32_t i = 0; i < P; ++i) {
        t.push_back({c0, id(i, 0), id(i + 1, 0)});    // normal +z
        t.push_back({c1, id(i + 1, nz), id(i, nz)});  // normal −z
      }
    } else {
      for (const auto& e : ear_clip(prof)) {
        t.push_back({id(e[0], 0), id(e[1], 0), id(e[2], 0)});
        t.push_back({id(e[0], nz), id(e[2], nz), id(e[1], nz)});
      }
    }
  }
  TriangleMesh mesh(std::move(v), std::move(t), "drum generator");
  MeshLimits limits;
  limits.require_closed = p.end_walls;
  limits.max_extent_m = std::max(limits.max_extent_m, kDrumMaxLength_m);  // a long drum's own
  validate_mesh(mesh, limits, "drum generator");
  return mesh;
}

ChargeFill charge_fill(double count, double diameter_m, double drum_volume_m3,
                       double packing_fraction) {
  ChargeFill f;
  f.solid_volume_m3 = count * kPi * diameter_m * diameter_m * diameter_m / 6.0;
  f.bulk_volume_m3 = f.solid_volume_m3 / packing_fraction;
  f.solid_fraction = f.solid_volume_m3 / drum_volume_m3;
  f.bulk_fraction = f.bulk_volume_m3 / drum_volume_m3;
  return f;
}

TriangleMesh load_drum_mesh(const io::ConfigSection& drum, const std::filesystem::path& base_dir) {
  const io::ConfigSection mesh = drum.section("mesh");
  if (mesh.has("file")) {
    std::filesystem::path file = mesh.get_string("file", "");
    if (file.is_relative()) file = base_dir / file;
    return import_mesh(file, MeshImportOptions::from_config(mesh));
  }
  return generate_drum_mesh(DrumParameters::from_config(drum));
}

}  // namespace sagmill::dem
