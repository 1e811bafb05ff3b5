# The DEM library: Eigen + OpenMP only (no I/O; apps/ stores and plots). One file per concept
# (docs/dem.md): the force law is the header dem/force_law.hpp.
add_library(tridem_dem STATIC
  src/params.cpp
  src/resolution.cpp
  src/assembly.cpp
  src/setup.cpp
  src/basement.cpp
  src/neighbours.cpp
  src/forces.cpp
  src/integrator.cpp
  src/simulation.cpp
  src/checkpoint.cpp
  src/finite.cpp
  src/growth.cpp
  src/observers.cpp
  src/run.cpp
  src/lab.cpp
  src/lab_fits.cpp
  src/lab_boundaries.cpp
  src/measures/profile.cpp
  src/measures/surface.cpp
  src/measures/beds.cpp
  src/measures/fault.cpp
  src/measures/velocity.cpp
  src/measures/compaction.cpp
  src/measures/voids.cpp
)
target_include_directories(tridem_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tridem_dem PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
# -fno-math-errno lets sqrt vectorise (IEEE sqrt is exact either way: results unchanged)
target_compile_options(tridem_dem PRIVATE -O3 -fno-math-errno)
