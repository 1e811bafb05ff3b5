# Header-only: the velocity field and the advection are templates on the scalar type so that
# ceres::Jet flows through them (fit/ differentiates the forward model automatically).
add_library(tridem_trishear INTERFACE)
target_include_directories(tridem_trishear INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tridem_trishear INTERFACE Eigen3::Eigen)
