#include "sim/campaign/mpi_world.hpp"

#include <cstdlib>
#include <limits>
#include <numeric>
#include <stdexcept>

#ifdef GPSATT_WITH_MPI
#include <mpi.h>
#endif

namespace gpsatt {

bool MpiWorld::available() {
#ifdef GPSATT_WITH_MPI
  return true;
#else
  return false;
#endif
}

MpiWorld::MpiWorld() {
#ifdef GPSATT_WITH_MPI
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr ||
                        std::getenv("PMI_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr;
  if (!launched) return;
  int already = 0;
  MPI_Initialized(&already);
  if (already == 0) {
    if (MPI_Init(nullptr, nullptr) != MPI_SUCCESS) throw std::runtime_error("MPI_Init failed");
    initialised_ = true;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
#endif
}

MpiWorld::~MpiWorld() {
#ifdef GPSATT_WITH_MPI
  if (initialised_) MPI_Finalize();
#endif
}

bool MpiWorld::all(bool flag) const {
#ifdef GPSATT_WITH_MPI
  if (size_ > 1) {
    int mine = flag ? 1 : 0, every = 0;
    MPI_Allreduce(&mine, &every, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD);
    return every != 0;
  }
#endif
  return flag;
}

std::vector<std::string> MpiWorld::gather(const std::string& text) const {
#ifdef GPSATT_WITH_MPI
  if (size_ > 1) {
    // Lengths first, then the texts; counts as int (MPI's), so each rank's text < 2 GiB.
    if (text.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      throw std::runtime_error("a rank's journal exceeds 2 GiB");
    const int length = static_cast<int>(text.size());
    std::vector<int> lengths(static_cast<std::size_t>(size_));
    MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::vector<int> offsets(static_cast<std::size_t>(size_), 0);
    std::string all;
    if (rank_ == 0) {
      std::exclusive_scan(lengths.begin(), lengths.end(), offsets.begin(), 0);
      all.resize(static_cast<std::size_t>(offsets.back() + lengths.back()));
    }
    MPI_Gatherv(text.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR,
                0, MPI_COMM_WORLD);
    std::vector<std::string> out;
    if (rank_ == 0) {
      for (int r = 0; r < size_; ++r)
        out.push_back(all.substr(static_cast<std::size_t>(offsets[static_cast<std::size_t>(r)]),
                                 static_cast<std::size_t>(lengths[static_cast<std::size_t>(r)])));
    }
    return out;
  }
#endif
  return {text};
}

std::string MpiWorld::broadcast(const std::string& text) const {
#ifdef GPSATT_WITH_MPI
  if (size_ > 1) {
    unsigned long long length = text.size();
    MPI_Bcast(&length, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
    std::string out = rank_ == 0 ? text : std::string(static_cast<std::size_t>(length), '\0');
    if (length > static_cast<unsigned long long>(std::numeric_limits<int>::max()))
      throw std::runtime_error("a broadcast text exceeds 2 GiB");
    MPI_Bcast(out.data(), static_cast<int>(length), MPI_CHAR, 0, MPI_COMM_WORLD);
    return out;
  }
#endif
  return text;
}

void MpiWorld::barrier() const {
#ifdef GPSATT_WITH_MPI
  if (size_ > 1) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

}  // namespace gpsatt
