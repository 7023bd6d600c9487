#include "sagmill/sweep/case_json.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

#include "sagmill/io/error.hpp"

namespace sagmill::sweep {
namespace {

using nlohmann::json;

json number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

json estimate(const Estimate& e) {
  return {{"mean", number(e.mean)}, {"err", number(e.err)}};
}

json estimates(const std::vector<Estimate>& v) {
  json a = json::array();
  for (const auto& e : v)
    a.push_back(estimate(e));
  return a;
}

std::string child(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string element(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw InputError("case record: key '" + path + "': " + what);
}

std::string type_of(const json& v) {
  return v.type_name();
}

// The JSON text of a value for messages and comparisons; bytes that are not UTF-8 are
// replaced rather than thrown on.
std::string text_of(const json& v) {
  return v.dump(-1, ' ', false, json::error_handler_t::replace);
}

// A value as shown in a message: its type and at most 60 characters of its text.
std::string shown(const json& v) {
  std::string t = text_of(v);
  if (t.size() > 60) t = t.substr(0, 57) + "...";
  return type_of(v) + " " + t;
}

const json& member(const json& obj, const std::string& path, const std::string& key) {
  if (!obj.is_object()) fail(path.empty() ? "(record)" : path, "expected an object");
  const auto it = obj.find(key);
  if (it == obj.end()) fail(child(path, key), "missing");
  return *it;
}

double to_double(const json& v, const std::string& path) {
  if (v.is_number()) return v.get<double>();
  if (v.is_string()) {
    const auto& s = v.get_ref<const std::string&>();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  fail(path, "expected a number (or \"nan\", \"inf\", \"-inf\"), got " + shown(v));
}

std::uint64_t to_u64(const json& v, const std::string& path) {
  if (v.is_number_unsigned()) return v.get<std::uint64_t>();
  if (v.is_number_integer() && v.get<std::int64_t>() >= 0) {
    return static_cast<std::uint64_t>(v.get<std::int64_t>());
  }
  fail(path, "expected a non-negative integer, got " + shown(v));
}

std::size_t to_size(const json& v, const std::string& path) {
  const std::uint64_t u = to_u64(v, path);
  if (u > std::numeric_limits<std::size_t>::max()) fail(path, "integer too large");
  return static_cast<std::size_t>(u);
}

int to_int(const json& v, const std::string& path) {
  if (v.is_number_integer()) {
    const std::int64_t i = v.get<std::int64_t>();
    if (v.is_number_unsigned() && v.get<std::uint64_t>() > std::numeric_limits<int>::max()) {
      fail(path, "integer too large");
    }
    if (i >= std::numeric_limits<int>::min() && i <= std::numeric_limits<int>::max()) {
      return static_cast<int>(i);
    }
  }
  fail(path, "expected an integer, got " + shown(v));
}

bool to_bool(const json& v, const std::string& path) {
  if (!v.is_boolean()) fail(path, "expected true or false, got " + shown(v));
  return v.get<bool>();
}

std::string to_string_value(const json& v, const std::string& path) {
  if (!v.is_string()) fail(path, "expected a string, got " + shown(v));
  return v.get<std::string>();
}

const json& to_array(const json& v, const std::string& path) {
  if (!v.is_array()) fail(path, "expected an array, got " + type_of(v));
  return v;
}

// Field readers: obj is the object at `path`.
double get_double(const json& obj, const std::string& path, const std::string& key) {
  return to_double(member(obj, path, key), child(path, key));
}
std::uint64_t get_u64(const json& obj, const std::string& path, const std::string& key) {
  return to_u64(member(obj, path, key), child(path, key));
}
std::size_t get_size(const json& obj, const std::string& path, const std::string& key) {
  return to_size(member(obj, path, key), child(path, key));
}
int get_int(const json& obj, const std::string& path, const std::string& key) {
  return to_int(member(obj, path, key), child(path, key));
}
bool get_bool(const json& obj, const std::string& path, const std::string& key) {
  return to_bool(member(obj, path, key), child(path, key));
}
std::string get_string(const json& obj, const std::string& path, const std::string& key) {
  return to_string_value(member(obj, path, key), child(path, key));
}

Estimate read_estimate(const json& v, const std::string& path) {
  if (!v.is_object()) fail(path, "expected an object {\"mean\", \"err\"}, got " + type_of(v));
  return {get_double(v, path, "mean"), get_double(v, path, "err")};
}
Estimate get_estimate(const json& obj, const std::string& path, const std::string& key) {
  return read_estimate(member(obj, path, key), child(path, key));
}

SpeedPoint read_point(const json& v, const std::string& path) {
  if (!v.is_object()) fail(path, "expected an object, got " + type_of(v));
  SpeedPoint p;
  p.omega_rad_s = get_double(v, path, "omega_rad_s");
  p.nz = get_estimate(v, path, "nz");
  p.nz_free = get_estimate(v, path, "nz_free");
  const std::string bins_path = child(path, "nz_bins");
  const json& bins = to_array(member(v, path, "nz_bins"), bins_path);
  for (std::size_t i = 0; i < bins.size(); ++i)
    p.nz_bins.push_back(read_estimate(bins[i], element(bins_path, i)));
  p.power_w = get_estimate(v, path, "power_w");
  p.torque_n_m = get_estimate(v, path, "torque_n_m");
  p.steady = get_bool(v, path, "steady");
  p.settle_s = get_double(v, path, "settle_s");
  p.average_s = get_double(v, path, "average_s");
  p.dem_seconds = get_double(v, path, "dem_seconds");
  return p;
}

OptimumStatus optimum_status_from_name(const std::string& s, const std::string& path) {
  if (s == "ok") return OptimumStatus::ok;
  if (s == "edge") return OptimumStatus::edge;
  if (s == "failed") return OptimumStatus::failed;
  fail(path, "optimum status '" + s + "': allowed: ok, edge, failed");
}

// Recursive comparison of two case_to_json trees; leaves compare by their JSON text, so
// doubles compare bit for bit (-0.0 differs from 0.0; "nan" equals "nan").
std::string diff(const json& a, const json& b, const std::string& path) {
  if (a.is_object() && b.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      const std::string p = child(path, it.key());
      const auto jt = b.find(it.key());
      if (jt == b.end()) return p;
      auto d = diff(*it, *jt, p);
      if (!d.empty()) return d;
    }
    for (auto it = b.begin(); it != b.end(); ++it) {
      if (a.find(it.key()) == a.end()) return child(path, it.key());
    }
    return "";
  }
  if (a.is_array() && b.is_array()) {
    if (a.size() != b.size())
      return path + " (length " + std::to_string(a.size()) + " vs " + std::to_string(b.size()) +
             ")";
    for (std::size_t i = 0; i < a.size(); ++i) {
      auto d = diff(a[i], b[i], element(path, i));
      if (!d.empty()) return d;
    }
    return "";
  }
  const std::string ta = text_of(a);
  const std::string tb = text_of(b);
  if (ta == tb && a.type() == b.type()) return "";
  return path + " (" + ta + " vs " + tb + ")";
}

json comparable(const CaseResult& r) {
  json j = case_to_json(r);
  j.erase("wall_s");
  j.erase("threads");
  return j;
}

}  // namespace

nlohmann::json case_to_json(const CaseResult& r) {
  json points = json::array();
  for (const auto& p : r.points) {
    points.push_back({{"omega_rad_s", number(p.omega_rad_s)},
                      {"nz", estimate(p.nz)},
                      {"nz_free", estimate(p.nz_free)},
                      {"nz_bins", estimates(p.nz_bins)},
                      {"power_w", estimate(p.power_w)},
                      {"torque_n_m", estimate(p.torque_n_m)},
                      {"steady", p.steady},
                      {"settle_s", number(p.settle_s)},
                      {"average_s", number(p.average_s)},
                      {"dem_seconds", number(p.dem_seconds)}});
  }
  const Optimum& o = r.optimum;
  return {{"case",
           {{"index", r.c.index},
            {"size_mm", number(r.c.size_mm)},
            {"number", r.c.number},
            {"seed", r.c.seed}}},
          {"status", to_string(r.status)},
          {"reason", r.reason},
          {"strategy", r.strategy},
          {"points", std::move(points)},
          {"optimum",
           {{"status", to_string(o.status)},
            {"omega_rad_s", number(o.omega_rad_s)},
            {"omega_err_rad_s", number(o.omega_err_rad_s)},
            {"nz_max", number(o.nz_max)},
            {"nz_max_err", number(o.nz_max_err)},
            {"argmax_index", o.argmax_index},
            {"points_used", o.points_used},
            {"note", o.note}}},
          {"power_at_optimum_w", estimate(r.power_at_optimum_w)},
          {"torque_at_optimum_n_m", estimate(r.torque_at_optimum_n_m)},
          {"full_drum_factor", number(r.full_drum_factor)},
          {"fill_seconds", number(r.fill_seconds)},
          {"dem_seconds", number(r.dem_seconds)},
          {"steps", r.steps},
          {"particles", r.particles},
          {"wall_s", number(r.wall_s)},
          {"threads", r.threads}};
}

CaseResult case_from_json(const nlohmann::json& j) {
  if (!j.is_object()) fail("(record)", "expected an object, got " + type_of(j));
  CaseResult r;
  const json& c = member(j, "", "case");
  if (!c.is_object()) fail("case", "expected an object, got " + type_of(c));
  r.c.index = get_size(c, "case", "index");
  r.c.size_mm = get_double(c, "case", "size_mm");
  r.c.number = get_size(c, "case", "number");
  r.c.seed = get_u64(c, "case", "seed");

  const std::string status = get_string(j, "", "status");
  try {
    r.status = case_status_from_string(status);
  } catch (const InputError& e) {
    fail("status", e.what());
  }
  r.reason = get_string(j, "", "reason");
  r.strategy = get_string(j, "", "strategy");
  const json& points = to_array(member(j, "", "points"), "points");
  for (std::size_t i = 0; i < points.size(); ++i)
    r.points.push_back(read_point(points[i], element("points", i)));

  const json& o = member(j, "", "optimum");
  if (!o.is_object()) fail("optimum", "expected an object, got " + type_of(o));
  r.optimum.status = optimum_status_from_name(get_string(o, "optimum", "status"), "optimum.status");
  r.optimum.omega_rad_s = get_double(o, "optimum", "omega_rad_s");
  r.optimum.omega_err_rad_s = get_double(o, "optimum", "omega_err_rad_s");
  r.optimum.nz_max = get_double(o, "optimum", "nz_max");
  r.optimum.nz_max_err = get_double(o, "optimum", "nz_max_err");
  r.optimum.argmax_index = get_size(o, "optimum", "argmax_index");
  r.optimum.points_used = get_size(o, "optimum", "points_used");
  r.optimum.note = get_string(o, "optimum", "note");

  r.power_at_optimum_w = get_estimate(j, "", "power_at_optimum_w");
  r.torque_at_optimum_n_m = get_estimate(j, "", "torque_at_optimum_n_m");
  r.full_drum_factor = get_double(j, "", "full_drum_factor");
  r.fill_seconds = get_double(j, "", "fill_seconds");
  r.dem_seconds = get_double(j, "", "dem_seconds");
  r.steps = get_u64(j, "", "steps");
  r.particles = get_size(j, "", "particles");
  r.wall_s = get_double(j, "", "wall_s");
  r.threads = get_int(j, "", "threads");
  return r;
}

bool same_result(const CaseResult& a, const CaseResult& b) {
  return first_difference(a, b).empty();
}

std::string first_difference(const CaseResult& a, const CaseResult& b) {
  return diff(comparable(a), comparable(b), "");
}

}  // namespace sagmill::sweep
