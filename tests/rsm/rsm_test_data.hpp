#pragma once
// Small datasets for the rsm tests, built as CSV text so they go through the same
// reader as a user's file.
#include <cmath>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "sagmill/io/csv.hpp"
#include "sagmill/rsm/design_data.hpp"

namespace sagmill::rsm::testdata {

/// The paper's Eq. (13) in raw units (number of particles, size in mm).
inline double eq13(double number, double size) {
  return 1.52698 + 8.785e-6 * number + 3.25734e-4 * size + 2.2246e-8 * number * size -
         3.79146e-10 * number * number + 1.69618e-7 * size * size;
}

/// A deterministic, roughly uniform "noise" in [−1, 1] (no RNG implementation dependence).
inline double wiggle(int i) {
  const double s = std::sin(12.9898 * (i + 1)) * 43758.5453;
  return 2.0 * (s - std::floor(s)) - 1.0;
}

/// A CSV text with columns size_mm, number, y over the paper's full grid (sizes 50..100
/// step 5, numbers 5000..15000 step 500), y = f(number, size).
inline std::string paper_grid_csv(const std::function<double(double, double)>& f) {
  std::ostringstream out;
  out.precision(17);
  out << "size_mm,number,y\n";
  for (int s = 50; s <= 100; s += 5) {
    for (int n = 5000; n <= 15000; n += 500)
      out << s << ',' << n << ',' << f(n, s) << '\n';
  }
  return out.str();
}

inline DesignData design(const std::string& csv, const std::vector<std::string>& factors,
                         const std::string& response = "y") {
  return design_from_table(io::parse_csv(csv, "test.csv"), factors, response);
}

/// Montgomery, Design and Analysis of Experiments, the chemical-process central composite
/// design (time min, temperature °F, yield %), 5 centre runs; R rsm's ChemReact without
/// its block.
inline std::string chem_react_csv() {
  return "time,temp,yield\n"
         "80,170,76.5\n80,180,77.0\n90,170,78.0\n90,180,79.5\n"
         "85,175,79.9\n85,175,80.3\n85,175,80.0\n85,175,79.7\n85,175,79.8\n"
         "92.07,175,78.4\n77.93,175,75.6\n85,182.07,78.5\n85,167.93,77.0\n";
}

}  // namespace sagmill::rsm::testdata
