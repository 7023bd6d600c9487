#include "sagmill/dem/measure/output_settings.hpp"

namespace sagmill::dem {

OutputSettings read_output_settings(const io::ConfigSection& root) {
  OutputSettings r;
  const auto out = root.section("output");
  r.vtk = out.get_bool("vtk", r.vtk);
  r.vtk_interval_s = out.get_double("vtk_interval_s", r.vtk_interval_s, {0.0, 1e6});
  r.png = out.get_bool("png", r.png);
  r.checkpoint_interval_s =
      out.get_double("checkpoint_interval_s", r.checkpoint_interval_s, {0.0, 1e6});
  return r;
}

}  // namespace sagmill::dem
