// Runs a campaign's runs: on threads (std::jthread workers) into the journal, or across the
// ranks of an MPI world; Ctrl-C (SIGINT, SIGTERM, SIGHUP) stops them at their next epoch, the
// runs stopped not journalled (their files removed), for --resume to run again.
#pragma once

#include <cstdint>
#include <exception>
#include <filesystem>
#include <string>

#include "sim/campaign/campaign.hpp"
#include "sim/campaign/definition.hpp"
#include "sim/campaign/mpi_world.hpp"
#include "sim/io/output_files.hpp"

namespace gpsatt::campaign {

// One run, start to end, as its journal line. Never throws: a failed run is a line too.
std::string execute_run(const Definition& d, std::int64_t index,
                        const std::filesystem::path& folder);
// This process's missing runs of the campaign on `threads` workers, then the final files.
CampaignOutcome execute(const Definition& d, const std::filesystem::path& folder, int threads,
                        std::int64_t max_runs, bool quiet);
// The same over the ranks of an MPI world.
CampaignOutcome execute_mpi(const Definition& d, const std::filesystem::path& folder,
                            const CampaignOptions& options, const MpiWorld& world);

// Runs `step` on every rank and agrees on its outcome before anything collective follows: if
// any rank failed, every rank throws (the failing ones their own error, the others a pointer
// to it), so that no rank is left waiting in a collective and MPI ends on every rank alike.
template <class Step>
void on_all_ranks(const MpiWorld& world, const char* what, Step&& step) {
  std::exception_ptr error;
  try {
    step();
  } catch (...) {
    error = std::current_exception();
  }
  if (world.all(!error)) return;
  if (error) std::rethrow_exception(error);
  throw OutputError(std::string("another MPI rank failed while ") + what +
                    " (its message is above); the campaign stopped on every rank");
}

}  // namespace gpsatt::campaign
