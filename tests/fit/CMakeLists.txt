tridem_add_test(test_fit
  SOURCES test_parameters.cpp test_residuals.cpp test_recovery.cpp test_convergence.cpp test_fault_blend.cpp test_growth.cpp
    test_defaults.cpp test_observations.cpp test_landscape.cpp test_bootstrap.cpp test_noise_floor.cpp
  LIBS tridem_fit)
# `tridem fit` end to end (writes run files through apps/io, runs the built binary).
tridem_add_test(test_fit_cli
  SOURCES test_fit_cli.cpp
  LIBS tridem_app)
