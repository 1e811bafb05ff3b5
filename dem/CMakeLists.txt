# Placeholder until the DEM sources land (issue 3).
add_library(tridem_dem INTERFACE)
target_include_directories(tridem_dem INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tridem_dem INTERFACE Eigen3::Eigen OpenMP::OpenMP_CXX)
