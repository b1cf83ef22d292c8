#pragma once
// Progress of a long stage over its items (frames, frame pairs, scans, keyframes): the stage calls
// the function with how many items are done out of how many. It may be called from several
// worker threads at once, with `done` not in order; the receiver serialises and keeps the largest.
// An empty function means nobody listens.

#include <cstddef>
#include <functional>

namespace headway::core {

using ProgressFn = std::function<void(std::size_t done, std::size_t total)>;

}  // namespace headway::core
