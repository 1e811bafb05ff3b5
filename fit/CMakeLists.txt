# The inversion library: NLopt global stage + Ceres polish over the templated trishear model.
# Takes plain data (Eigen arrays, FitProblem); never reads or writes files.
add_library(tridem_fit STATIC
  src/parameters.cpp
  src/defaults.cpp
  src/problem.cpp
  src/observations.cpp
  src/evaluator.cpp
  src/global.cpp
  src/polish.cpp
  src/uncertainty.cpp
  src/minima.cpp
  src/bootstrap.cpp
  src/growth.cpp
  src/fit.cpp
  src/noise_floor.cpp
)
target_include_directories(tridem_fit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# No errno from sqrt/pow/log: they inline into the Jet arithmetic (values unchanged).
target_compile_options(tridem_fit PRIVATE -fno-math-errno)

# NLopt's C API (nlopt.h). Debian ships a CMake config (target NLopt::nlopt); fall back to a
# plain header/library search where the config is missing or names no target.
if(NOT TARGET NLopt::nlopt)
  find_path(TRIDEM_NLOPT_INCLUDE nlopt.h REQUIRED)
  find_library(TRIDEM_NLOPT_LIBRARY nlopt REQUIRED)
  add_library(NLopt::nlopt UNKNOWN IMPORTED)
  set_target_properties(NLopt::nlopt PROPERTIES
    IMPORTED_LOCATION ${TRIDEM_NLOPT_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${TRIDEM_NLOPT_INCLUDE})
endif()

target_link_libraries(tridem_fit PUBLIC tridem_trishear Ceres::ceres Eigen3::Eigen PRIVATE NLopt::nlopt)
