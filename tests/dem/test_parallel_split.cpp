// The split of the pair and gather passes between threads (src/dem/parallel.hpp) adapts
// from call to call, and the results stay bit-identical only because, whatever the shares,
// every chunk runs exactly once, each thread takes one contiguous run of chunks in thread
// order, and a thread's run starts on a whole group of `align` chunks (the reaction blocks).
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <cmath>
#include <vector>

#include "../../src/dem/parallel.hpp"

namespace sagmill::dem {
namespace {

using detail::chunk_count;
using detail::for_each_chunk_weighted;
using detail::kChunk;
using detail::ThreadSplit;

TEST(ThreadSplit, EveryChunkOnceInContiguousAlignedRunsWhateverTheShares) {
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
        std::vector<int> owner(chunks, -1);
        std::atomic<int> bad_range{0};
        // A cost estimate that changes from call to call, and real work that does not
        // follow it, so that the shares keep moving.
        auto cost = [&](std::size_t c) { return 1.0 + static_cast<double>((c * 7 + call) % 5); };
        for_each_chunk_weighted(
            n, split, cost,
            [&](std::size_t c, std::size_t begin, std::size_t end) {
              runs[c].fetch_add(1);
              owner[c] = omp_get_thread_num();
              if (begin != c * kChunk || end != std::min(n, begin + kChunk)) bad_range.fetch_add(1);
              volatile double x = 0.0;
              for (std::size_t k = 0; k < (c < chunks / 3 ? 20000u : 2000u); ++k)
                x = x + std::sqrt(static_cast<double>(k));
            },
            align);
        EXPECT_EQ(bad_range.load(), 0);
        for (std::size_t c = 0; c < chunks; ++c)
          ASSERT_EQ(runs[c].load(), 1) << "call " << call << " chunk " << c;
        for (std::size_t c = 1; c < chunks; ++c) {
          ASSERT_GE(owner[c], owner[c - 1]) << "call " << call << ": runs out of thread order";
          if (owner[c] != owner[c - 1]) {
            ASSERT_EQ(c % align, 0u) << "call " << call << ": a run starts inside a group";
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

}  // namespace
}  // namespace sagmill::dem
