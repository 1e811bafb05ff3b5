#pragma once
// The sweep's optional MPI layer: under `mpirun -n N tridem sweep ...` each rank takes the cases
// i with i % N == rank; without MPI (not built, or not launched by mpirun) there is one rank.
// Only `tridem sweep` initialises MPI, so its child processes never see it.
#include <string>

namespace tridem::app::study {

class MpiWorld {
 public:
  MpiWorld();   // initialises MPI when built with it and launched by an MPI launcher
  ~MpiWorld();  // finalises it
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;

  [[nodiscard]] int rank() const { return rank_; }
  [[nodiscard]] int size() const { return size_; }
  [[nodiscard]] bool active() const { return active_; }
  void barrier() const;
  [[nodiscard]] long sum(long value) const;  // over all ranks (value itself without MPI)

  // Ranks on this node (for the default --jobs: the cores are shared among them).
  [[nodiscard]] int local_size() const { return local_size_; }

 private:
  int rank_ = 0, size_ = 1, local_size_ = 1;
  bool active_ = false;
};

// True if this binary was built with MPI (TRIDEM_HAVE_MPI).
bool mpi_built();

}  // namespace tridem::app::study
