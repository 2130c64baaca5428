// basin/core/parallel.hpp — run independent jobs on a few threads, deterministically.
//
// parallel_for(n, threads, job) calls job(i) once for every i in [0, n), on up to `threads`
// threads (the caller's included; threads ≤ 1 runs serially). Jobs are handed out in index
// order, but a job must depend only on i (write its own slot, draw from its own Rng stream,
// e.g. Rng(seed).split(i)), so the results never depend on the thread count or timing. If
// jobs throw, every job still runs, and the exception of the lowest index is rethrown.
#pragma once

#include <cstddef>
#include <functional>

namespace basin {

void parallel_for(std::size_t n, std::size_t threads, const std::function<void(std::size_t)>& job);

}  // namespace basin
