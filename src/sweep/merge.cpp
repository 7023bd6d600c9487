#include "sagmill/sweep/merge.hpp"

#include <algorithm>
#include <map>
#include <utility>

#include "sagmill/io/error.hpp"
#include "sagmill/sweep/case_json.hpp"
#include "sagmill/sweep/journal.hpp"

namespace sagmill::sweep {

MergedSweep merge_journals(const std::vector<std::filesystem::path>& paths) {
  if (paths.empty()) throw InputError("merge: no journals given");
  MergedSweep out;
  std::filesystem::path hash_source;
  struct Seen {
    std::size_t at;  // index in out.cases
    std::filesystem::path source;
  };
  std::map<std::string, Seen> by_key;
  std::map<std::size_t, std::pair<std::string, std::filesystem::path>> key_of_index;
  for (const auto& path : paths) {
    JournalContents c = Journal::load(path);
    if (c.config_hash.empty()) continue;
    if (out.config_hash.empty()) {
      out.config_hash = c.config_hash;
      hash_source = path;
    } else if (c.config_hash != out.config_hash) {
      throw InputError("merge: journals of different sweeps: " + hash_source.string() +
                       " has config_hash " + out.config_hash + ", " + path.string() +
                       " has config_hash " + c.config_hash);
    }
    for (auto& r : c.cases) {
      const std::string key = r.c.key();
      const auto it = by_key.find(key);
      if (it != by_key.end()) {
        const std::string d = first_difference(out.cases[it->second.at], r);
        if (!d.empty()) {
          throw InputError("merge: case " + key + " has different results in " +
                           it->second.source.string() + " and " + path.string() +
                           " (first difference: " + d + ")");
        }
        continue;
      }
      const auto [slot, fresh] = key_of_index.emplace(r.c.index, std::make_pair(key, path));
      if (!fresh) {
        throw InputError("merge: plan index " + std::to_string(r.c.index) + " is case " +
                         slot->second.first + " in " + slot->second.second.string() + " but case " +
                         key + " in " + path.string() + " (journals of different plans?)");
      }
      by_key.emplace(key, Seen{out.cases.size(), path});
      out.cases.push_back(std::move(r));
    }
  }
  std::stable_sort(out.cases.begin(), out.cases.end(),
                   [](const CaseResult& a, const CaseResult& b) { return a.c.index < b.c.index; });
  return out;
}

}  // namespace sagmill::sweep
