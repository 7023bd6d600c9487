#include "sagmill/analytic/theory_config.hpp"

namespace sagmill::analytic {

TheoryConfig read_theory_config(const io::ConfigSection& root) {
  using R = TheoryRanges;
  TheoryConfig c;
  c.diameter_m = root.section("drum").get_double("diameter_m", c.diameter_m, R::diameter_m());
  const auto sp = root.section("speed");
  c.min_rad_s = sp.get_double("min_rad_s", c.min_rad_s, R::speed_rad_s());
  c.max_rad_s = sp.get_double("max_rad_s", c.max_rad_s, R::speed_rad_s());
  c.step_rad_s = sp.get_double("step_rad_s", c.step_rad_s, R::step_rad_s());
  const auto ball = root.section("ball");
  c.ball_diameter_m = ball.get_double("diameter_m", c.ball_diameter_m, R::ball_diameter_m());
  c.ball_density_kg_m3 = ball.get_double("density_kg_m3", c.ball_density_kg_m3, R::density_kg_m3());
  c.gravity_m_s2 =
      root.section("physics").get_double("gravity_m_s2", c.gravity_m_s2, R::gravity_m_s2());
  return c;
}

}  // namespace sagmill::analytic
