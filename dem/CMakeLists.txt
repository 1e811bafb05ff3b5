# The DEM library: Eigen + OpenMP only (no I/O; apps/ stores and plots).
add_library(tridem_dem STATIC
  src/params.cpp
  src/assembly.cpp
  src/simulation.cpp
  src/observers.cpp
  src/run.cpp
  src/bench.cpp
)
target_include_directories(tridem_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tridem_dem PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
# -fno-math-errno lets sqrt vectorise (IEEE sqrt is exact either way: results unchanged)
target_compile_options(tridem_dem PRIVATE -O3 -fno-math-errno)

# Standalone tool for measurements (assembly timing, gravity strain, speed); not installed.
add_executable(dem_probe tools/dem_probe.cpp)
target_link_libraries(dem_probe PRIVATE tridem_dem)
