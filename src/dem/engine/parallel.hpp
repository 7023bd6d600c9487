#pragma once
// Work split into fixed-size chunks of particles. Anything a chunk appends to goes into
// that chunk's own buffer, and buffers are joined in chunk order, so the result does not
// depend on how many threads ran or which thread took which chunk.
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "sagmill/dem/engine/parallel_threshold.hpp"

namespace sagmill::dem::detail {

constexpr std::size_t kChunk = 256;
// Below this many particles a loop runs on one thread (see parallel_threshold.hpp).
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
  std::vector<double> got;     // the estimated cost each thread ran in the last call
  // Each thread's run of groups still to claim, [front, back) packed in one word (front in
  // the high half) so that its owner (from the front) and a thief (from the back) claim a
  // group with one compare-and-swap and never both the same one.
  struct alignas(64) Run {
    std::atomic<std::uint64_t> span{0};
  };
  std::unique_ptr<Run[]> runs;
  std::size_t run_count = 0;
  std::size_t stolen = 0;  ///< groups run by a thread other than their run's owner, last call
};

/// The first chunk of thread k's run: the group boundary (a multiple of `align`, or the
/// end) whose cost prefix is nearest to the shares of threads 0..k-1 (monotone in k, so the
/// runs neither overlap nor leave gaps).
inline std::size_t split_boundary(const ThreadSplit& split, std::size_t chunks, std::size_t align,
                                  std::size_t k) {
  const std::vector<double>& prefix = split.prefix;
  const std::size_t groups = (chunks + align - 1) / align;
  auto at = [&](std::size_t g) { return std::min(g * align, chunks); };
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
}

/// Claims one group from the back of the run (of `nt` threads' runs) with the most groups
/// left; false when every run is empty.
inline bool steal_group(ThreadSplit& split, std::size_t nt, std::uint64_t& group) {
  for (;;) {
    std::size_t victim = nt;
    std::uint64_t most = 0;
    for (std::size_t v = 0; v < nt; ++v) {
      const std::uint64_t span = split.runs[v].span.load(std::memory_order_relaxed);
      const std::uint64_t f = span >> 32, b = span & 0xffffffffu;
      if (b > f && b - f > most) most = b - f, victim = v;
    }
    if (victim == nt) return false;
    std::atomic<std::uint64_t>& theirs = split.runs[victim].span;
    std::uint64_t span = theirs.load(std::memory_order_relaxed);
    while ((span >> 32) < (span & 0xffffffffu)) {
      if (theirs.compare_exchange_weak(span, span - 1, std::memory_order_acq_rel)) {
        group = (span & 0xffffffffu) - 1;
        return true;
      }
    }
  }
}

/// After a weighted pass: each thread's rate (cost per second), then the shares moved
/// halfway towards equal finishing times for the next pass.
inline void update_shares(ThreadSplit& split, std::size_t threads) {
  // A thread that had nothing to do keeps a small share so that it is measured again.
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

/// As for_each_chunk (each thread one contiguous run of chunks, so no two threads write
/// the same cache lines), but the runs hold shares of cost(chunk) instead of equal
/// numbers of chunks: in a drum the dense charge sits on one side, and equal particle
/// counts gave one thread 60 % of the pair work. The estimate is not exact (a 10k drum:
/// one thread busy 0.20 s, the other 0.31 s), so every call also times each thread and
/// moves the shares halfway towards equal times for the next call: share ∝ the cost a
/// thread got through per second. A run starts at a multiple of `align` chunks, so that
/// groups of `align` chunks run in order on one thread (the pair pass's reaction blocks);
/// the group boundary nearest to the thread's share is taken. Since the shares only follow
/// the last call, and a group may be a tenth of the pass (10k particles in reaction blocks
/// of 1024), a thread that finishes its run early takes whole groups from the back of the
/// run with most left (measured: the 10k bed's pair pass had one thread busy 1.24 s and
/// the other 1.02 s). Which thread runs a group never changes a result.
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
  if (split.run_count < threads) {
    split.runs = std::make_unique<ThreadSplit::Run[]>(threads);
    split.run_count = threads;
  }
  split.stolen = 0;
#pragma omp parallel num_threads(static_cast <int>(threads))
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const auto nt = static_cast<std::size_t>(omp_get_num_threads());
    // This thread's block starts at the group boundary whose cost prefix is nearest to
    // its share (monotone in k, so the blocks neither overlap nor leave gaps).
    const std::size_t cb = t == 0 ? 0 : split_boundary(split, chunks, align, t);
    const std::size_t ce = t + 1 == nt ? chunks : split_boundary(split, chunks, align, t + 1);
    const double t0 = omp_get_wtime();
    // Runs in group units (cb and ce are group boundaries, or the end).
    const std::uint64_t gb = (cb + align - 1) / align, ge = (ce + align - 1) / align;
    std::atomic<std::uint64_t>& mine = split.runs[t].span;
    mine.store(gb << 32 | ge, std::memory_order_relaxed);
#pragma omp barrier
    double got = 0.0;
    std::size_t stolen = 0;
    auto run_group = [&](std::uint64_t g) {
      const std::size_t c0 = static_cast<std::size_t>(g) * align;
      const std::size_t c1 = std::min(chunks, c0 + align);
      for (std::size_t c = c0; c < c1; ++c)
        run(c);
      got += prefix[c1] - prefix[c0];
    };
    // Own run from the front.
    for (;;) {
      std::uint64_t span = mine.load(std::memory_order_relaxed);
      std::uint64_t g;
      do {
        g = span >> 32;
        if (g >= (span & 0xffffffffu)) break;
      } while (!mine.compare_exchange_weak(span, (g + 1) << 32 | (span & 0xffffffffu),
                                           std::memory_order_acq_rel));
      if (g >= (span & 0xffffffffu)) break;
      run_group(g);
    }
    // Then the back of the run with the most groups left, one group at a time.
    for (std::uint64_t g; steal_group(split, nt, g);) {
      run_group(g);
      ++stolen;
    }
    if (t < threads) {
      split.busy[t] = omp_get_wtime() - t0;
      split.got[t] = got;
    }
#pragma omp atomic
    split.stolen += stolen;
  }
  update_shares(split, threads);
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
