// The split of the pair and gather passes between threads (src/dem/engine/parallel.hpp) adapts
// from call to call, and a thread that finishes early takes groups from another's run. The
// results stay bit-identical only because, whatever the shares and whoever steals, every
// chunk runs exactly once and each group of `align` chunks (a reaction block) runs whole,
// in chunk order, on one thread.
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <cmath>
#include <vector>

#include "dem/engine/parallel.hpp"

namespace sagmill::dem {
namespace {

using detail::chunk_count;
using detail::for_each_chunk_weighted;
using detail::kChunk;
using detail::ThreadSplit;

TEST(ThreadSplit, EveryChunkOnceAndEveryGroupWholeOnOneThreadWhateverTheShares) {
  const int saved = omp_get_max_threads();
  const std::size_t n = 41 * kChunk + 17;  // 42 chunks, the last one short
  const std::size_t chunks = chunk_count(n);
  for (const std::size_t align : {std::size_t{1}, std::size_t{4}}) {
    for (const int threads : {1, 2, 3}) {
      SCOPED_TRACE("align " + std::to_string(align) + ", threads " + std::to_string(threads));
      omp_set_num_threads(threads);
      ThreadSplit split;
      for (int call = 0; call < 25; ++call) {
        std::vector<std::atomic<int>> runs(chunks);
        std::vector<std::vector<std::size_t>> sequence(static_cast<std::size_t>(threads));
        std::atomic<int> bad_range{0};
        // A cost estimate that changes from call to call, and real work that does not
        // follow it, so that the shares keep moving and threads run out at different times.
        auto cost = [&](std::size_t c) { return 1.0 + static_cast<double>((c * 7 + call) % 5); };
        for_each_chunk_weighted(
            n, split, cost,
            [&](std::size_t c, std::size_t begin, std::size_t end) {
              runs[c].fetch_add(1);
              sequence[static_cast<std::size_t>(omp_get_thread_num())].push_back(c);
              if (begin != c * kChunk || end != std::min(n, begin + kChunk)) bad_range.fetch_add(1);
              volatile double x = 0.0;
              for (std::size_t k = 0; k < (c < chunks / 3 ? 20000u : 2000u); ++k)
                x = x + std::sqrt(static_cast<double>(k));
            },
            align);
        EXPECT_EQ(bad_range.load(), 0);
        for (std::size_t c = 0; c < chunks; ++c)
          ASSERT_EQ(runs[c].load(), 1) << "call " << call << " chunk " << c;
        // In each thread's sequence a group starts at its first chunk and continues, chunk by
        // chunk, to its last.
        for (const auto& seq : sequence) {
          for (std::size_t k = 0; k < seq.size(); ++k) {
            const std::size_t c = seq[k];
            if (c % align == 0) continue;
            ASSERT_GT(k, 0u) << "call " << call << ": a thread began inside a group";
            ASSERT_EQ(seq[k - 1], c - 1) << "call " << call << ": a group was split or reordered";
          }
        }
        if (threads > 1) {
          ASSERT_EQ(split.share.size(), static_cast<std::size_t>(threads));
          double sum = 0.0;
          for (const double s : split.share) {
            EXPECT_GT(s, 0.0);
            sum += s;
          }
          EXPECT_NEAR(sum, 1.0, 1e-12);
        }
      }
    }
  }
  omp_set_num_threads(saved);
}

TEST(ThreadSplit, AThreadThatRunsOutTakesGroupsFromAnother) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(2);
  const std::size_t n = 64 * kChunk;
  const std::size_t chunks = chunk_count(n);
  ThreadSplit split;
  // The estimate says every chunk costs the same, but the second half is 20 times dearer:
  // with the even first split, the first thread is done long before the second.
  std::vector<std::atomic<int>> runs(chunks);
  for_each_chunk_weighted(
      n, split, [](std::size_t) { return 1.0; },
      [&](std::size_t c, std::size_t, std::size_t) {
        runs[c].fetch_add(1);
        volatile double x = 0.0;
        for (std::size_t k = 0; k < (c < chunks / 2 ? 1000u : 20000u); ++k)
          x = x + std::sqrt(static_cast<double>(k));
      },
      4);
  for (std::size_t c = 0; c < chunks; ++c)
    ASSERT_EQ(runs[c].load(), 1) << "chunk " << c;
  EXPECT_GT(split.stolen, 0u);
  omp_set_num_threads(saved);
}

}  // namespace
}  // namespace sagmill::dem
