// The one thread pool of gpsatt: a campaign's runs, gpsatt paper's studies.
#pragma once

#include <cstddef>
#include <functional>

namespace gpsatt {

// Runs job(0), job(1), … job(count − 1) on `threads` workers (std::jthread), each taking the
// next index as it finishes one. A worker takes no new index once stop() is true, or once a job
// has thrown; the first exception thrown is rethrown when every worker has joined.
void run_jobs(std::size_t count, int threads, const std::function<void(std::size_t)>& job,
              const std::function<bool()>& stop = {});

}  // namespace gpsatt
