# apps: run files, checkpoints, the simulate CLI (helper dem-app). Other apps tests: add a line.
tridem_add_test(test_apps_simulate SOURCES test_simulate.cpp LIBS tridem_app)
tridem_add_test(test_apps_hdf5 SOURCES test_hdf5.cpp LIBS tridem_app)
tridem_add_test(test_apps_simulate_plot SOURCES test_simulate_plot.cpp LIBS tridem_app)
tridem_add_test(test_apps_canvas SOURCES test_canvas.cpp LIBS tridem_app)
