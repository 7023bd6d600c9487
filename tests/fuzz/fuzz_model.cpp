// libFuzzer target: a model file (sag_fit's JSON) through rsm::parse_model and a prediction
// with its interval at the design centre and corner, as sag_fit predict and sag_control do.
// Bad input must end as a sagmill::InputError; anything else is a finding.
// tests/fuzz/README.md.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include "sagmill/io/error.hpp"
#include "sagmill/rsm/prediction.hpp"
#include "sagmill/rsm/response_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto model = sagmill::rsm::parse_model(text, "fuzz.json");
    for (int corner = 0; corner < 2; ++corner) {
      std::map<std::string, double> at;
      for (const auto& f : model.factors)
        at[f.name] = corner ? f.high : 0.5 * (f.low + f.high);
      try {
        (void)sagmill::rsm::predict_with_interval(model, at, 0.95);
      } catch (const sagmill::InputError&) {
      }
    }
  } catch (const sagmill::InputError&) {
  }
  return 0;
}
