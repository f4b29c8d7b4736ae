// The MPI world of a campaign spread over ranks (`mpirun -n P gpsatt mc ...`), or a world of
// one process when gpsatt was built without MPI or not started by an MPI launcher. MPI is
// initialised only under a launcher (OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK set), so a
// plain `gpsatt mc` never starts MPI's singleton machinery.
#pragma once

#include <string>
#include <vector>

namespace gpsatt {

class MpiWorld {
 public:
  MpiWorld();   // MPI_Init under a launcher
  ~MpiWorld();  // MPI_Finalize
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;

  static bool available();  // built with MPI
  int rank() const { return rank_; }
  int size() const { return size_; }
  // Every rank's flag combined by logical and (a collective decision, e.g. "input valid").
  bool all(bool flag) const;
  // Each rank's text, gathered at rank 0 (in rank order); empty on the other ranks.
  std::vector<std::string> gather(const std::string& text) const;
  void barrier() const;
  // Rank 0's text, on every rank.
  std::string broadcast(const std::string& text) const;

 private:
  bool initialised_ = false;
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace gpsatt
