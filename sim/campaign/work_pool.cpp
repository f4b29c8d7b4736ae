#include "sim/campaign/work_pool.hpp"

#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace gpsatt {

void run_jobs(std::size_t count, int threads, const std::function<void(std::size_t)>& job,
              const std::function<bool()>& stop) {
  std::atomic<std::size_t> next{0};
  std::mutex mutex;  // guards `failure`
  std::exception_ptr failure;
  {
    std::vector<std::jthread> workers;
    for (int w = 0; w < threads; ++w) {
      workers.emplace_back([&] {
        for (;;) {
          {
            const std::lock_guard lock(mutex);
            if (failure) return;
          }
          if (stop && stop()) return;
          const std::size_t k = next.fetch_add(1);
          if (k >= count) return;
          try {
            job(k);
          } catch (...) {
            const std::lock_guard lock(mutex);
            if (!failure) failure = std::current_exception();
            return;
          }
        }
      });
    }
  }  // the workers join here
  if (failure) std::rethrow_exception(failure);
}

}  // namespace gpsatt
