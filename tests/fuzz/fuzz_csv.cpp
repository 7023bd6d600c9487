// libFuzzer target: CSV text through io::parse_csv, every cell through CsvTable::number, a
// small table through rsm's design and fit (the path sag_fit takes), and a round trip: a table
// written back by io::CsvWriter reads as the same cells. Bad input must end as a
// sagmill::InputError; anything else is a finding. tests/fuzz/README.md.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "sagmill/io/csv.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/rsm/design_data.hpp"
#include "sagmill/rsm/fit.hpp"
#include "sagmill/rsm/model_terms.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  sagmill::io::CsvTable table;
  try {
    table = sagmill::io::parse_csv(text, "fuzz.csv");
  } catch (const sagmill::InputError&) {
    return 0;
  }
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    for (std::size_t c = 0; c < table.header.size(); ++c) {
      try {
        (void)table.number(r, c);
      } catch (const sagmill::InputError&) {
      }
    }
  }
  // What CsvWriter writes, parse_csv reads back cell for cell.
  sagmill::io::CsvWriter w(table.header);
  for (const auto& row : table.rows)
    w.row(row);
  const auto again = sagmill::io::parse_csv(w.str(), "round trip");
  if (again.header != table.header || again.rows != table.rows) std::abort();
  if (table.header.size() >= 3 && table.rows.size() <= 40) {
    try {
      const auto d = sagmill::rsm::design_from_table(table, {table.header[0], table.header[1]},
                                                     table.header[2]);
      (void)sagmill::rsm::fit_response_surface(d, sagmill::rsm::ModelOrder::quadratic);
    } catch (const sagmill::InputError&) {
    }
  }
  return 0;
}
