# apps: run files, checkpoints, the simulate CLI (helper dem-app). Other apps tests: add a line.
tridem_add_test(test_apps_simulate SOURCES test_simulate.cpp LIBS tridem_app)
tridem_add_test(test_apps_blowup SOURCES test_blowup.cpp LIBS tridem_app)  # a blow-up stops cleanly
# issue 27: a full disk, a file size limit, signals, memory limits; the sweep and the report
tridem_add_test(test_apps_failures SOURCES test_failures.cpp test_failures_sweep.cpp LIBS tridem_app)
tridem_add_test(test_apps_hdf5 SOURCES test_hdf5.cpp LIBS tridem_app)
tridem_add_test(test_apps_simulate_plot SOURCES test_simulate_plot.cpp LIBS tridem_app)
tridem_add_test(test_apps_canvas SOURCES test_canvas.cpp LIBS tridem_app)
tridem_add_test(test_apps_chart SOURCES test_chart.cpp LIBS tridem_app)
tridem_add_test(test_apps_format SOURCES test_format.cpp LIBS tridem_app)
tridem_add_test(test_apps_plot_fit SOURCES test_plot_fit.cpp LIBS tridem_app)
tridem_add_test(test_apps_figure_text SOURCES test_figure_text.cpp LIBS tridem_app)  # no text leaves a figure
tridem_add_test(test_apps_fit_record SOURCES test_fit_record.cpp LIBS tridem_app)
tridem_add_test(test_apps_fit_forms SOURCES test_fit_forms.cpp LIBS tridem_app)  # JSON vs HDF5, key by key
tridem_add_test(test_apps_fit_estimators SOURCES test_fit_estimators.cpp LIBS tridem_app)  # horizons, noise floor, fit-benchmark
tridem_add_test(test_apps_fit_estimators_cli SOURCES test_fit_estimators_cli.cpp LIBS tridem_app)
tridem_add_test(test_apps_damaged_files SOURCES test_damaged_files.cpp LIBS tridem_app)  # corrupted run files
tridem_add_test(test_apps_run_reader SOURCES test_run_reader.cpp LIBS tridem_app)  # lazy reader, fit store
tridem_add_test(test_apps_bad_input SOURCES test_bad_input.cpp LIBS tridem_app)  # every subcommand
# issue 27 part 1: the fuzz corpus (seeds and findings) through the fuzz targets' readers
tridem_add_test(test_apps_fuzz_corpus SOURCES test_fuzz_corpus.cpp ../fuzz/fuzz_readers.cpp LIBS tridem_app)
target_include_directories(test_apps_fuzz_corpus PRIVATE ${PROJECT_SOURCE_DIR}/tests/fuzz)
tridem_add_test(test_apps_lab SOURCES test_lab_cli.cpp LIBS tridem_app)  # tridem lab
# tridem sweep (helper "sweep"); the 2-rank test needs MPI at configure time, else it is skipped.
tridem_add_test(test_apps_sweep SOURCES test_sweep.cpp test_sweep_cases.cpp test_sweep_measures.cpp LIBS tridem_app)
tridem_add_test(test_apps_measures SOURCES test_measures.cpp test_sweep_voids.cpp LIBS tridem_app)  # helper "measures"
tridem_add_test(test_apps_resolution SOURCES test_resolution_cli.cpp LIBS tridem_app)
tridem_add_test(test_apps_plot_ps SOURCES test_plot_ps.cpp LIBS tridem_app)
# The statements: the statistics and rules library alone (no I/O), and the declarations, the result
# model and its renderers (statements.md, statements.csv, the report's HTML).
tridem_add_test(test_apps_verdicts SOURCES test_verdicts.cpp LIBS tridem_verdicts)
tridem_add_test(test_apps_verdict_stats SOURCES test_verdict_stats.cpp LIBS tridem_verdicts)
tridem_add_test(test_apps_ancova SOURCES test_ancova.cpp LIBS tridem_verdicts)
tridem_add_test(test_apps_statements SOURCES test_statements.cpp LIBS tridem_app)
tridem_add_test(test_apps_estimators SOURCES test_estimators.cpp LIBS tridem_app)
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(test_apps_sweep PRIVATE TRIDEM_HAVE_MPI=1 TRIDEM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
tridem_add_test(test_apps_trishear SOURCES test_trishear_cli.cpp LIBS tridem_app)
tridem_add_test(test_apps_plot_calibration SOURCES test_plot_calibration.cpp LIBS tridem_app)

# The run file and the report read by the programs users own (issue 12): h5py (docs/examples),
# ParaView (xvfb-run pvbatch) and headless Chromium. Inputs made once by the fixture "readers";
# each reader test exits 77 (ctest: skipped, with its message) where its program is absent.
# /usr/bin/python3: the Debian python that has python3-h5py (not a pyenv python).
set(readers_dir ${CMAKE_CURRENT_BINARY_DIR}/readers)
set(readers_src ${CMAKE_CURRENT_SOURCE_DIR}/readers)
add_test(NAME "readers: a tiny run file and study folder"
         COMMAND bash ${readers_src}/make_inputs.sh $<TARGET_FILE:tridem> ${readers_dir})
# ~20 s in a Release build; the sanitizer build's fits take minutes.
set_tests_properties("readers: a tiny run file and study folder" PROPERTIES FIXTURES_SETUP readers
                     LABELS readers TIMEOUT 1800)
add_test(NAME "readers: the h5py example docs/examples/read_run.py draws a frame"
         COMMAND /usr/bin/python3 ${readers_src}/h5py_example.py ${PROJECT_SOURCE_DIR} ${readers_dir}/run.h5 ${readers_dir})
add_test(NAME "readers: ParaView opens run.xdmf (points, arrays, time steps)"
         COMMAND bash ${readers_src}/paraview_xdmf.sh ${readers_dir}/run.xdmf 300 3)
add_test(NAME "readers: tridem report in headless Chromium at 1400 and 390 px (first screen, images, no overflow, no console message)"
         COMMAND /usr/bin/python3 ${readers_src}/report_chromium.py $<TARGET_FILE:tridem> ${readers_dir}/study ${readers_dir})
set_tests_properties("readers: the h5py example docs/examples/read_run.py draws a frame" PROPERTIES LABELS "readers;h5py")
set_tests_properties("readers: ParaView opens run.xdmf (points, arrays, time steps)" PROPERTIES LABELS "readers;paraview")
set_tests_properties("readers: tridem report in headless Chromium at 1400 and 390 px (first screen, images, no overflow, no console message)"
                     PROPERTIES LABELS "readers;chromium")
set_tests_properties("readers: the h5py example docs/examples/read_run.py draws a frame"
                     "readers: ParaView opens run.xdmf (points, arrays, time steps)"
                     "readers: tridem report in headless Chromium at 1400 and 390 px (first screen, images, no overflow, no console message)"
                     PROPERTIES FIXTURES_REQUIRED readers SKIP_RETURN_CODE 77 TIMEOUT 300)
tridem_add_test(test_apps_normal SOURCES test_normal_fault.cpp LIBS tridem_app)  # normal faults (issue 13 part 3)
tridem_add_test(test_apps_layers SOURCES test_layers.cpp LIBS tridem_app)  # layered covers (issue 13 part 2)
tridem_add_test(test_apps_growth SOURCES test_growth.cpp LIBS tridem_app)  # growth strata (issue 13 part 1)

# tridem export/import lammps (issue 13 part 4): the exported files and the importer here; the
# runs under LAMMPS (2 MPI ranks, 200 steps) exit 77 (skipped) where lmp or mpirun is absent.
tridem_add_test(test_apps_lammps SOURCES test_lammps.cpp LIBS tridem_app)
foreach(check run still fall)
  add_test(NAME "lammps: ${check}"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lammps/lammps_run.sh $<TARGET_FILE:tridem>
                   ${CMAKE_CURRENT_BINARY_DIR}/lammps ${check})
  set_tests_properties("lammps: ${check}" PROPERTIES LABELS lammps SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()
