// libFuzzer target: a TOML config through io::Config and the validators that read no other
// file (sag_theory's config, sag_dem's [run], [steady_state], [probes] and [output]), then
// reject_unknown_keys. Bad input must end as a sagmill::InputError; anything else (another
// exception, a crash, a sanitizer report, a hang) is a finding. tests/fuzz/README.md.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "sagmill/analytic/theory_config.hpp"
#include "sagmill/dem/measure/mill_run.hpp"
#include "sagmill/dem/measure/output_settings.hpp"
#include "sagmill/dem/measure/probes.hpp"
#include "sagmill/io/config.hpp"
#include "sagmill/io/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto cfg = sagmill::io::Config::parse(text, "fuzz.toml");
    const auto root = cfg.root();
    (void)sagmill::analytic::read_theory_config(root);
    auto protocol = sagmill::dem::RunProtocol::from_config(root);
    protocol.validate("fuzz.toml");
    auto probes = sagmill::dem::ProbeSettings::from_config(root.section("probes"));
    probes.drum_radius_m = 3.0;  // as MillRun sets them from the drum
    probes.drum_length_m = 4.0;
    probes.drum_volume_m3 = 100.0;
    probes.validate();
    (void)sagmill::dem::read_output_settings(root);
    cfg.reject_unknown_keys();
  } catch (const sagmill::InputError&) {
    // refused with a message: the expected outcome for bad input
  }
  return 0;
}
