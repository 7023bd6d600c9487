#pragma once
// When the engine's loops go parallel (a low header: the chunk helpers and the tests need
// the number, not the Simulation).
#include <cstddef>

namespace sagmill::dem {

/// Loops over fewer particles than this run on one thread: waking an OpenMP team costs
/// more than the work (and far more on a loaded machine). Results do not depend on it.
inline constexpr std::size_t kSerialBelow = 2048;

}  // namespace sagmill::dem
