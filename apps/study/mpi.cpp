#include "study/mpi.hpp"

#include <cstdlib>

#ifdef TRIDEM_HAVE_MPI
#include <mpi.h>
#endif

namespace tridem::app::study {

#ifdef TRIDEM_HAVE_MPI
namespace {

// Launched by mpirun / mpiexec (Open MPI, or a PMI-based launcher)?
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

}  // namespace
#endif

bool mpi_built() {
#ifdef TRIDEM_HAVE_MPI
  return true;
#else
  return false;
#endif
}

MpiWorld::MpiWorld() {
#ifdef TRIDEM_HAVE_MPI
  if (!launched_by_mpi()) return;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) MPI_Init(nullptr, nullptr);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm local;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &local);
  MPI_Comm_size(local, &local_size_);
  MPI_Comm_free(&local);
  active_ = true;
#endif
}

MpiWorld::~MpiWorld() {
#ifdef TRIDEM_HAVE_MPI
  if (active_) MPI_Finalize();
#endif
}

void MpiWorld::barrier() const {
#ifdef TRIDEM_HAVE_MPI
  if (active_) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

long MpiWorld::sum(long value) const {
#ifdef TRIDEM_HAVE_MPI
  if (active_) {
    long total = 0;
    MPI_Allreduce(&value, &total, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
    return total;
  }
#endif
  return value;
}

}  // namespace tridem::app::study
