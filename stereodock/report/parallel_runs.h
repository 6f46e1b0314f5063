// Independent runs spread over threads: each thread takes the next run not started, so the
// runs' results depend only on their index, never on the thread or the order they end in.
// The one job runner of the report's experiments (`stereodock report`: the paper's
// experiments, suites, sweep cells).
#pragma once

#include <cstddef>
#include <functional>

namespace stereodock::report {

/// Calls `run(i)` for every i in [0, count) on max(1, threads) threads (the calling thread
/// being one of them) and returns when all have ended. `done`, when set, is called under a
/// lock as each run ends, with its index (for progress lines). `run` must be safe to call
/// concurrently for different indices. An exception from `run` or `done` stops the runs not
/// yet started and is rethrown here (the first one) after every thread has ended.
void RunOnThreads(std::size_t count, int threads, const std::function<void(std::size_t)>& run,
                  const std::function<void(std::size_t)>& done = {});

}  // namespace stereodock::report
