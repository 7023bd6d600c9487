#include "sagmill/analytic/theory_config.hpp"

namespace sagmill::analytic {

TheoryConfig read_theory_config(const io::ConfigSection& root) {
  using io::Range;
  TheoryConfig c;
  c.diameter_m = root.section("drum").get_double("diameter_m", c.diameter_m, Range::positive());
  const auto sp = root.section("speed");
  c.min_rad_s = sp.get_double("min_rad_s", c.min_rad_s, Range::non_negative());
  c.max_rad_s = sp.get_double("max_rad_s", c.max_rad_s, Range::non_negative());
  c.step_rad_s = sp.get_double("step_rad_s", c.step_rad_s, Range::positive());
  const auto ball = root.section("ball");
  c.ball_diameter_m = ball.get_double("diameter_m", c.ball_diameter_m, Range::positive());
  c.ball_density_kg_m3 = ball.get_double("density_kg_m3", c.ball_density_kg_m3, Range::positive());
  c.gravity_m_s2 =
      root.section("physics").get_double("gravity_m_s2", c.gravity_m_s2, Range::positive());
  return c;
}

}  // namespace sagmill::analytic
