#pragma once
// Joining the journals of a sweep's shards (array jobs, separate nodes) into one result
// set: all must come from the same sweep (config hash), and a case recorded by more than
// one shard must have the same result in each (all but wall_s and threads).
#include <filesystem>
#include <string>
#include <vector>

#include "sagmill/sweep/case_result.hpp"

namespace sagmill::sweep {

struct MergedSweep {
  std::string config_hash;
  std::vector<CaseResult> cases;  ///< the union, in plan order (Case::index); first kept
};

/// Reads the journals (Journal::load: a torn last line is ignored) and joins their cases.
/// InputError: no paths; journals of different config hashes (naming both files and both
/// hashes); a case with different results in two places (naming the files, the key and
/// the first difference); two different cases with the same plan index. A journal with no
/// complete header line (a shard that never started) adds nothing and is not compared.
MergedSweep merge_journals(const std::vector<std::filesystem::path>& paths);

}  // namespace sagmill::sweep
