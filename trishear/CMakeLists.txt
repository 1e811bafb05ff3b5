# The velocity field and the single-point advection are header templates on the scalar type so
# that ceres::Jet flows through them (fit/ differentiates the forward model automatically); the
# library adds validation, flat beds, the OpenMP many-point forward/backward and the model beds.
add_library(tridem_trishear STATIC src/trishear.cpp src/beds.cpp)
target_include_directories(tridem_trishear PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tridem_trishear PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
