# trishear module: the velocity field's analytic properties, the kinematics' exact cases, the model beds.
tridem_add_test(test_trishear_field SOURCES test_field.cpp LIBS tridem_trishear Ceres::ceres)
tridem_add_test(test_trishear_kinematics SOURCES test_kinematics.cpp LIBS tridem_trishear Ceres::ceres)
tridem_add_test(test_trishear_beds SOURCES test_beds.cpp LIBS tridem_trishear)
tridem_add_test(test_trishear_growth SOURCES test_growth.cpp LIBS tridem_trishear)
