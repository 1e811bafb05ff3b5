tridem_add_test(test_dem
  SOURCES test_force_law.cpp test_integrator.cpp test_model.cpp test_observers.cpp test_params.cpp
          test_fault_model.cpp
  LIBS tridem_dem)
# Measures of DEM runs (dem/measures.hpp).
tridem_add_test(test_dem_measures SOURCES test_measures.cpp LIBS tridem_dem)
