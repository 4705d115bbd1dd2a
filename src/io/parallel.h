// parallelFor: the one worker pool of neckval (full runs, report plotting,
// sweeps, diagnosis fits). Runs f(i) for every i < n on min(jobs, n)
// threads, the caller's included; items are taken in index order, each
// result must go to its own slot (so the thread count cannot change a
// result). An exception from one item does not stop the others; the first
// one caught is rethrown when all have finished. One Simbody system per
// item: f must not share a MultibodySystem across items.
#pragma once
#include <cstddef>
#include <functional>

namespace neckval {

void parallelFor(std::size_t n, int jobs, const std::function<void(std::size_t)>& f);

}  // namespace neckval
