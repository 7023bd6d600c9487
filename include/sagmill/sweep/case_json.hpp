#pragma once
// A case result as JSON, losslessly: every field of CaseResult (and of its Case,
// SpeedPoints, Estimates and Optimum) is written, doubles read back bit for bit (finite
// ones as JSON numbers in the shortest round-trip form; NaN and ±infinity, which JSON
// has no numbers for, as the strings "nan", "inf", "-inf"), and the status enums as
// their names ("ok", "edge", "failed"). This is the record the journal stores one per
// line and shards exchange.
#include <string>

#include <nlohmann/json.hpp>

#include "sagmill/sweep/case_result.hpp"

namespace sagmill::sweep {

/// The JSON object of a case result (keys in sorted order; no "kind" key).
nlohmann::json case_to_json(const CaseResult& r);

/// The inverse of case_to_json. A missing key or a value of the wrong type (or out of
/// range for its field) is an InputError naming the key's path, e.g. "points[2].nz.err".
/// Keys it does not know are ignored.
CaseResult case_from_json(const nlohmann::json& j);

/// True when two results agree bit for bit in everything that does not vary between
/// runs, i.e. in every field except wall_s and threads.
bool same_result(const CaseResult& a, const CaseResult& b);

/// The first field (as a key path of case_to_json) where two results differ, ignoring
/// wall_s and threads; "" when same_result(a, b).
std::string first_difference(const CaseResult& a, const CaseResult& b);

}  // namespace sagmill::sweep
