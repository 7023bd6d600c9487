#include "sagmill/sweep/case_result.hpp"

#include "sagmill/io/csv.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::sweep {

std::string Case::key() const {
  return "size_mm=" + io::format_double(size_mm) + ",number=" + std::to_string(number);
}

const char* to_string(CaseStatus s) {
  switch (s) {
    case CaseStatus::ok:
      return "ok";
    case CaseStatus::edge:
      return "edge";
    case CaseStatus::failed:
      return "failed";
  }
  return "failed";
}

CaseStatus case_status_from_string(const std::string& s) {
  if (s == "ok") return CaseStatus::ok;
  if (s == "edge") return CaseStatus::edge;
  if (s == "failed") return CaseStatus::failed;
  throw InputError("case status '" + s + "': allowed: ok, edge, failed");
}

}  // namespace sagmill::sweep
