#include "sagmill/io/vtk_writer.hpp"

#include <cstdio>
#include <stdexcept>

#include "sagmill/io/atomic_file.hpp"

namespace sagmill::io {
namespace {

void append_number(std::string& out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  out += buf;
}

void append_triple(std::string& out, const std::array<double, 3>& p) {
  append_number(out, p[0]);
  out += ' ';
  append_number(out, p[1]);
  out += ' ';
  append_number(out, p[2]);
  out += '\n';
}

std::string safe_name(const std::string& name) {
  std::string s = name;
  for (char& c : s) {
    if (c == ' ' || c == '\t' || c == '\n') c = '_';
  }
  return s.empty() ? "unnamed" : s;
}

}  // namespace

std::string vtk_polydata_text(const VtkPolyData& data) {
  const std::size_t n = data.points.size();
  std::string title = data.title.substr(0, 255);
  for (char& c : title) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  std::string out = "# vtk DataFile Version 3.0\n" + title + "\nASCII\nDATASET POLYDATA\n";
  out += "POINTS " + std::to_string(n) + " double\n";
  for (const auto& p : data.points)
    append_triple(out, p);
  if (!data.triangles.empty()) {
    out += "POLYGONS " + std::to_string(data.triangles.size()) + " " +
           std::to_string(4 * data.triangles.size()) + "\n";
    for (const auto& t : data.triangles) {
      for (const int i : t) {
        if (i < 0 || static_cast<std::size_t>(i) >= n) {
          throw std::invalid_argument("VTK: triangle index out of range");
        }
      }
      out += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) +
             "\n";
    }
  } else if (n > 0) {
    // Points need vertex cells to be drawn by most readers.
    out += "VERTICES " + std::to_string(n) + " " + std::to_string(2 * n) + "\n";
    for (std::size_t i = 0; i < n; ++i)
      out += "1 " + std::to_string(i) + "\n";
  }
  if (!data.point_scalars.empty() || !data.point_vectors.empty()) {
    out += "POINT_DATA " + std::to_string(n) + "\n";
  }
  for (const auto& s : data.point_scalars) {
    if (s.values.size() != n) throw std::invalid_argument("VTK: scalar '" + s.name + "' length");
    out += "SCALARS " + safe_name(s.name) + " double 1\nLOOKUP_TABLE default\n";
    for (const double v : s.values) {
      append_number(out, v);
      out += '\n';
    }
  }
  for (const auto& v : data.point_vectors) {
    if (v.values.size() != n) throw std::invalid_argument("VTK: vector '" + v.name + "' length");
    out += "VECTORS " + safe_name(v.name) + " double\n";
    for (const auto& p : v.values)
      append_triple(out, p);
  }
  return out;
}

void write_vtk_polydata(const std::filesystem::path& path, const VtkPolyData& data) {
  write_file_atomically(path, vtk_polydata_text(data));
}

}  // namespace sagmill::io
