tridem_add_test(test_dem
  SOURCES test_force_law.cpp test_integrator.cpp test_model.cpp test_observers.cpp test_params.cpp
          test_fault_model.cpp
  LIBS tridem_dem)
# Limb and surface measures of the study (helper "measures").
tridem_add_test(test_dem_limb SOURCES test_limb_measures.cpp LIBS tridem_dem)
