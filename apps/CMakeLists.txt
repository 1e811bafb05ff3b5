set(TRIDEM_LIBRARY_VERSIONS "Eigen ${Eigen3_VERSION}, Ceres ${Ceres_VERSION}, NLopt ${NLopt_VERSION}, HDF5 ${HDF5_VERSION}, \
CLI11 ${CLI11_VERSION}, toml++ ${tomlplusplus_VERSION}, nlohmann-json ${nlohmann_json_VERSION}, cairo ${CAIRO_VERSION}, \
OpenMP ${OpenMP_CXX_VERSION}, ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.hpp @ONLY)

# The commit of the source tree, read at configure time (the report shows it); "unknown" without
# git or outside a work tree. HEAD and the branch's ref are configure dependencies, so a commit or
# a checkout re-runs this before the next build. "-dirty" says the tree had changes when CMake ran.
set(TRIDEM_GIT_COMMIT "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=12
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} RESULT_VARIABLE git_status
                  OUTPUT_VARIABLE git_describe OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(git_status EQUAL 0 AND NOT git_describe STREQUAL "")
    set(TRIDEM_GIT_COMMIT ${git_describe})
    execute_process(COMMAND ${GIT_EXECUTABLE} symbolic-ref -q HEAD
                    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                    OUTPUT_VARIABLE git_ref OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    foreach(git_file HEAD ${git_ref} packed-refs)
      execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --path-format=absolute --git-path ${git_file}
                      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                      OUTPUT_VARIABLE git_path OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      if(EXISTS "${git_path}")
        set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${git_path}")
      endif()
    endforeach()
  endif()
endif()
configure_file(version_commit.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/version_commit.hpp @ONLY)

# The statements' statistics and rules (apps/study/verdicts): plain values in, a result model out;
# no file, stream or HDF5, so its tests feed it numbers alone.
add_library(tridem_verdicts STATIC study/verdicts/stats.cpp study/verdicts/stats_dist.cpp study/verdicts/stats_tests.cpp study/verdicts/ancova.cpp study/verdicts/rules.cpp study/verdicts/model.cpp)
target_include_directories(tridem_verdicts PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tridem_verdicts PUBLIC Eigen3::Eigen)  # ancova.cpp: least squares

# Everything but main(): the CLI, config (toml++), HDF5/CSV I/O and cairo figures. Kept as a library so
# tests can call the I/O code directly.
add_library(tridem_app STATIC
  commands/trishear.cpp commands/simulate.cpp commands/bench.cpp commands/fit.cpp commands/fit_benchmark.cpp commands/plot.cpp
  commands/sweep.cpp commands/report.cpp commands/export.cpp commands/import.cpp commands/lab.cpp
  common/atomic_file.cpp common/progress.cpp common/format.cpp common/signals.cpp common/activity.cpp
  config/dem_params.cpp config/toml_file.cpp config/config_file.cpp config/simulate_config.cpp
  io/hdf5.cpp io/hdf5_data.cpp io/csv.cpp io/run_file.cpp io/run_checks.cpp io/run_reader.cpp
  io/run_recorder.cpp io/assembly_cache.cpp io/fit_record.cpp io/fit_files.cpp
  io/fit_schema.cpp io/fit_json.cpp io/fit_hdf5.cpp io/fit_summary.cpp
  io/fit_input.cpp io/run_growth.cpp io/run_observe.cpp io/synthetic_run.cpp io/lammps_model.cpp io/lammps_dumps.cpp
  plot/page.cpp plot/canvas.cpp plot/trishear_figure.cpp plot/dem_frame.cpp plot/fit_figures.cpp plot/study_figures.cpp plot/sweep_ps.cpp plot/chart.cpp plot/calibration_figure.cpp plot/ps_figure.cpp plot/lab_figure.cpp
  study/cases.cpp study/measure.cpp study/ensemble.cpp study/tables.cpp study/surface_tables.cpp study/runner.cpp
  study/folder.cpp study/mpi.cpp study/estimators.cpp study/estimator_tables.cpp
  study/statements/declarations.cpp study/statements/selection.cpp study/statements/evaluate.cpp
  study/statements/text.cpp study/statements/markdown.cpp study/statements/csv.cpp
  report/html.cpp report/statements_html.cpp report/study_report.cpp report/figures.cpp report/answer.cpp
)
# Shipped data (cached assemblies, scenarios) in the source tree.
target_compile_definitions(tridem_app PRIVATE TRIDEM_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_include_directories(tridem_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(tridem_app PUBLIC
  tridem_verdicts tridem_trishear tridem_dem tridem_fit
  CLI11::CLI11 tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json hdf5::hdf5 PkgConfig::CAIRO OpenMP::OpenMP_CXX)

# `tridem sweep` over MPI ranks is optional (helper "sweep"): without MPI the sweep runs locally.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_link_libraries(tridem_app PUBLIC MPI::MPI_CXX)
  set_source_files_properties(study/mpi.cpp PROPERTIES COMPILE_DEFINITIONS TRIDEM_HAVE_MPI=1)
endif()

add_executable(tridem main.cpp)
target_link_libraries(tridem PRIVATE tridem_app)

# Fit benchmark (helper "fit"): bench_fit [pairs|traces|model|all] [points]
add_executable(bench_fit bench/bench_fit.cpp)
target_link_libraries(bench_fit PRIVATE tridem_fit)

# Trishear benchmark (helper "trishear"): bench_trishear [repeats] [accuracy] [increments]
add_executable(bench_trishear bench/bench_trishear.cpp)
target_link_libraries(bench_trishear PRIVATE tridem_trishear)

# The Python module tridem (apps/python, docs/python.md), when pybind11 and Python were found.
if(TRIDEM_HAVE_PYTHON)
  add_subdirectory(python)
endif()
