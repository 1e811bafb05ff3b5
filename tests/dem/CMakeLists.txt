tridem_add_test(test_dem
  SOURCES test_force_law.cpp test_integrator.cpp test_model.cpp test_observers.cpp test_params.cpp
          test_fault_model.cpp test_layers.cpp
  LIBS tridem_dem)
# Measures of DEM runs (dem/measures.hpp).
tridem_add_test(test_dem_measures SOURCES test_measures.cpp LIBS tridem_dem)
tridem_add_test(test_dem_resolution SOURCES test_resolution.cpp LIBS tridem_dem)
# Laboratory tests of the bonded cover (dem/lab.hpp).
tridem_add_test(test_dem_lab SOURCES test_lab.cpp LIBS tridem_dem)
tridem_add_test(test_dem_bed_measures SOURCES test_bed_measures.cpp LIBS tridem_dem)
tridem_add_test(test_dem_zone_measures SOURCES test_zone_measures.cpp LIBS tridem_dem)
# Cavities, overhangs and scarps (dem::surface_voids) on assemblies with known answers.
tridem_add_test(test_dem_void_measures SOURCES test_void_measures.cpp LIBS tridem_dem)
# Normal faults (Params::sense): kinematics of the dropped hanging wall, checkpoints.
tridem_add_test(test_dem_normal SOURCES test_normal_fault.cpp LIBS tridem_dem)
# Growth strata (dem/growth.hpp): deposition, tags, determinism across threads and checkpoints.
tridem_add_test(test_dem_growth SOURCES test_growth.cpp LIBS tridem_dem)
# A blow-up stops cleanly (docs/dem.md "Blow-up"); the cell grid's guard is internal (dem/src).
tridem_add_test(test_dem_blowup SOURCES test_blowup.cpp test_cell_grid.cpp test_run_stop.cpp LIBS tridem_dem)
target_include_directories(test_dem_blowup PRIVATE ${PROJECT_SOURCE_DIR}/dem/src)
