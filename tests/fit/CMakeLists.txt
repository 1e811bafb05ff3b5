tridem_add_test(test_fit
  SOURCES test_parameters.cpp test_residuals.cpp test_recovery.cpp
  LIBS tridem_fit)
