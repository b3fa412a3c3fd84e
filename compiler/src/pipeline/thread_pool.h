// Runs fn(0..count) over a fixed number of threads. Jobs write to their own slot, so results
// do not depend on the thread count or on scheduling.
#pragma once

#include <cstddef>
#include <functional>

namespace brdfbake::compiler {

// Returns after every job ran. If jobs threw, rethrows the exception of the lowest job index
// (deterministic whatever the scheduling). threads <= 0 means all hardware threads.
void parallel_for(std::size_t count, int threads, const std::function<void(std::size_t)>& fn);

}  // namespace brdfbake::compiler
