# apps: run files, checkpoints, the simulate CLI (helper dem-app). Other apps tests: add a line.
tridem_add_test(test_apps_simulate SOURCES test_simulate.cpp LIBS tridem_app)
tridem_add_test(test_apps_hdf5 SOURCES test_hdf5.cpp LIBS tridem_app)
tridem_add_test(test_apps_simulate_plot SOURCES test_simulate_plot.cpp LIBS tridem_app)
tridem_add_test(test_apps_canvas SOURCES test_canvas.cpp LIBS tridem_app)
tridem_add_test(test_apps_plot_fit SOURCES test_plot_fit.cpp LIBS tridem_app)
tridem_add_test(test_apps_fit_record SOURCES test_fit_record.cpp LIBS tridem_app)
# tridem sweep (helper "sweep"); the 2-rank test needs MPI at configure time, else it is skipped.
tridem_add_test(test_apps_sweep SOURCES test_sweep.cpp LIBS tridem_app)
tridem_add_test(test_apps_measures SOURCES test_measures.cpp LIBS tridem_app)  # helper "measures"
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(test_apps_sweep PRIVATE TRIDEM_HAVE_MPI=1 TRIDEM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
tridem_add_test(test_apps_trishear SOURCES test_trishear_cli.cpp LIBS tridem_app)
tridem_add_test(test_apps_plot_calibration SOURCES test_plot_calibration.cpp LIBS tridem_app)  # helper "calfig"
