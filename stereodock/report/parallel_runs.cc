// Independent runs spread over threads (parallel_runs.h).
#include "stereodock/report/parallel_runs.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace stereodock::report {

void RunOnThreads(std::size_t count, int threads, const std::function<void(std::size_t)>& run,
                  const std::function<void(std::size_t)>& done) {
  std::atomic<std::size_t> next{0};
  std::mutex lock;
  std::exception_ptr failure;
  auto work = [&] {
    for (std::size_t i = next++; i < count; i = next++) {
      try {
        run(i);
        std::lock_guard<std::mutex> guard(lock);
        if (done) done(i);
      } catch (...) {
        std::lock_guard<std::mutex> guard(lock);
        if (!failure) failure = std::current_exception();
        next = count;  // no new runs
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(1, threads); ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace stereodock::report
