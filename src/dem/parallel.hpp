#pragma once
// Work split into fixed-size chunks of particles. Anything a chunk appends to goes into
// that chunk's own buffer, and buffers are joined in chunk order, so the result does not
// depend on how many threads ran or which thread took which chunk.
#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <vector>

#include "sagmill/dem/simulation.hpp"

namespace sagmill::dem::detail {

constexpr std::size_t kChunk = 256;
// Below this many particles a loop runs on one thread (see simulation.hpp).
constexpr long kParallelMin = static_cast<long>(kSerialBelow);

inline std::size_t chunk_count(std::size_t n) {
  return (n + kChunk - 1) / kChunk;
}

/// Calls f(chunk, begin, end) for every chunk of [0, n), in parallel. Static: each thread
/// takes one contiguous block of chunks. The pair pass scatters its reaction writes to
/// spatial neighbours; with interleaved (dynamic) chunks two threads would keep writing
/// the same cache lines (measured: 1.63x instead of 1.84x on two threads).
template <class F>
void for_each_chunk(std::size_t n, F&& f) {
  const auto chunks = static_cast<long>(chunk_count(n));
#pragma omp parallel for schedule(static) if (static_cast <long>(n) >= kParallelMin)
  for (long c = 0; c < chunks; ++c) {
    const std::size_t begin = static_cast<std::size_t>(c) * kChunk;
    const std::size_t end = begin + kChunk < n ? begin + kChunk : n;
    f(static_cast<std::size_t>(c), begin, end);
  }
}

/// How for_each_chunk_weighted shares a pass between threads, kept by the caller from one
/// call of the same pass to the next: each thread's share of the estimated cost, and the
/// prefix sums of the cost (scratch).
struct ThreadSplit {
  std::vector<double> share;   // one per thread, sums to 1
  std::vector<double> prefix;  // cost prefix over the chunks
  std::vector<double> busy;    // each thread's time in the last call (s)
  std::vector<double> got;     // the estimated cost each thread got in the last call
};

/// As for_each_chunk (each thread one contiguous block of chunks, so no two threads write
/// the same cache lines), but the blocks hold shares of cost(chunk) instead of equal
/// numbers of chunks: in a drum the dense charge sits on one side, and equal particle
/// counts gave one thread 60 % of the pair work. The estimate is not exact (a 10k drum:
/// one thread busy 0.20 s, the other 0.31 s), so every call also times each thread and
/// moves the shares halfway towards equal times for the next call: share ∝ the cost a
/// thread got through per second. Only the split adapts, never a result. A thread's block
/// starts at a multiple of `align` chunks, so that groups of `align` chunks run in order
/// on one thread (the pair pass's reaction blocks); the group boundary nearest to the
/// thread's share is taken.
template <class Cost, class F>
void for_each_chunk_weighted(std::size_t n, ThreadSplit& split, Cost&& cost, F&& f,
                             std::size_t align = 1) {
  const std::size_t chunks = chunk_count(n);
  auto run = [&](std::size_t c) {
    const std::size_t begin = c * kChunk;
    const std::size_t end = begin + kChunk < n ? begin + kChunk : n;
    f(c, begin, end);
  };
  const auto threads = static_cast<std::size_t>(omp_get_max_threads());
  if (static_cast<long>(n) < kParallelMin || threads == 1) {
    for (std::size_t c = 0; c < chunks; ++c)
      run(c);
    return;
  }
  std::vector<double>& prefix = split.prefix;
  prefix.assign(chunks + 1, 0.0);
  for (std::size_t c = 0; c < chunks; ++c)
    prefix[c + 1] = prefix[c] + cost(c);
  if (split.share.size() != threads)
    split.share.assign(threads, 1.0 / static_cast<double>(threads));
  split.busy.assign(threads, 0.0);
  split.got.assign(threads, 0.0);
#pragma omp parallel num_threads(static_cast <int>(threads))
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const auto nt = static_cast<std::size_t>(omp_get_num_threads());
    // This thread's block starts at the group boundary whose cost prefix is nearest to
    // its share (monotone in k, so the blocks neither overlap nor leave gaps).
    const std::size_t groups = (chunks + align - 1) / align;
    auto at = [&](std::size_t g) { return std::min(g * align, chunks); };
    auto first_at = [&](std::size_t k) {
      double before = 0.0;
      for (std::size_t q = 0; q < k && q < split.share.size(); ++q)
        before += split.share[q];
      const double target = prefix[chunks] * before;
      std::size_t lo = 0, hi = groups;  // first boundary g with prefix[at(g)] >= target
      while (lo < hi) {
        const std::size_t mid = (lo + hi) / 2;
        if (prefix[at(mid)] < target) {
          lo = mid + 1;
        } else {
          hi = mid;
        }
      }
      if (lo > 0 && target - prefix[at(lo - 1)] < prefix[at(lo)] - target) --lo;
      return at(lo);
    };
    const std::size_t cb = t == 0 ? 0 : first_at(t);
    const std::size_t ce = t + 1 == nt ? chunks : first_at(t + 1);
    const double t0 = omp_get_wtime();
    for (std::size_t c = cb; c < ce; ++c)
      run(c);
    if (t < threads) {
      split.busy[t] = omp_get_wtime() - t0;
      split.got[t] = prefix[ce] - prefix[cb];
    }
  }
  // Rates (cost per second), then shares halfway towards equal finishing times. A thread
  // that had nothing to do keeps a small share so that it is measured again.
  // (`got` becomes the rate in place: no allocation per pass.)
  double total_rate = 0.0;
  std::vector<double>& rate = split.got;
  for (std::size_t t = 0; t < threads; ++t) {
    rate[t] = split.busy[t] > 0.0 && rate[t] > 0.0 ? rate[t] / split.busy[t] : 0.0;
    total_rate += rate[t];
  }
  if (!(total_rate > 0.0)) return;
  double sum = 0.0;
  for (std::size_t t = 0; t < threads; ++t) {
    const double want = std::max(rate[t] / total_rate, 0.05 / static_cast<double>(threads));
    split.share[t] = 0.5 * split.share[t] + 0.5 * want;
    sum += split.share[t];
  }
  for (double& s : split.share)
    s /= sum;
}

/// As for_each_chunk, but threads take chunks one at a time as they finish: for passes
/// whose cost per chunk varies (the gather, where wall contacts cluster at the shell) and
/// whose writes stay inside the chunk, so that no two threads share cache lines.
template <class F>
void for_each_chunk_balanced(std::size_t n, F&& f) {
  const auto chunks = static_cast<long>(chunk_count(n));
#pragma omp parallel for schedule(dynamic, 1) if (static_cast <long>(n) >= kParallelMin)
  for (long c = 0; c < chunks; ++c) {
    const std::size_t begin = static_cast<std::size_t>(c) * kChunk;
    const std::size_t end = begin + kChunk < n ? begin + kChunk : n;
    f(static_cast<std::size_t>(c), begin, end);
  }
}

/// Σ term(i) over [0, n) in a fixed association: per-chunk partial sums added in chunk
/// order. Same bits for any thread count.
template <class F>
double deterministic_sum(std::size_t n, F&& term) {
  const std::size_t chunks = chunk_count(n);
  double total = 0.0;
  if (chunks == 0) return total;
  double* partial = new double[chunks];
  for_each_chunk(n, [&](std::size_t c, std::size_t b, std::size_t e) {
    double s = 0.0;
    for (std::size_t i = b; i < e; ++i)
      s += term(i);
    partial[c] = s;
  });
  for (std::size_t c = 0; c < chunks; ++c)
    total += partial[c];
  delete[] partial;
  return total;
}

}  // namespace sagmill::dem::detail
