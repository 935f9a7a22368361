#pragma once
/// \file core/parallel.hpp
/// Independent work items on several threads (gain design's runs, robustness sweeps).

#include <functional>

namespace underact {

/// The number of threads `requested` means: itself if positive, else the machine's cores.
int thread_count(int requested);

/// Runs f(0) .. f(count - 1) on up to `threads` threads, each item once; f must be safe to call
/// concurrently. The first exception thrown by an item is rethrown here once all have stopped
/// (items not yet started are skipped).
void parallel_for(int count, int threads, const std::function<void(int)>& f);

}  // namespace underact
