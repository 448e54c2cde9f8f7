#pragma once
// The machine's cores for work whose parts are independent: decoding the
// frames of a series, resampling its slices, the body mask's per-slice
// steps. Each part writes only its own output, so the result is the same,
// byte for byte, whatever the number of threads and whatever order the
// parts run in; only the time changes.
//
// Threads are started for the call and joined before it returns (a few
// tens of microseconds against the milliseconds a part takes): no pool
// outlives the import, and nothing runs behind a caller's back.

#include <cstddef>
#include <functional>

namespace volfocus {

// How many threads parallelFor uses when asked for 0: the cores this
// process may run on (sched_getaffinity, which a systemd CPUAffinity= or a
// container narrows), at least 1.
int availableCores();

// Runs part(i) for every i in [0, count) on up to `threads` threads (0: all
// available cores), the calling thread being one of them; parts are handed
// out one at a time, in order, so that long and short parts even out.
// `part` must not throw (errors are values: each part keeps its own).
void parallelFor(std::size_t count, int threads, const std::function<void(std::size_t)>& part);

}  // namespace volfocus
