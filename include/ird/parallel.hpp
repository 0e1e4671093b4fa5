// Deterministic data parallelism: work item i always writes slot i, so results do not depend
// on the thread count or the scheduling.
#pragma once

#include <functional>

namespace ird {

/// Number of threads to use: `requested` if positive, else all hardware threads.
int resolve_threads(int requested);

/// Calls body(i) for i in [0, n) on `threads` threads (work-stealing by atomic counter).
/// The first exception thrown by a body is rethrown after all threads have joined.
/// `on_done(done)` is called from the calling thread's worker as items finish (for progress).
void parallel_for(int n, int threads, const std::function<void(int)>& body,
                  const std::function<void(int)>& on_done = {});

}  // namespace ird
