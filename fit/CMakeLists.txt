# Placeholder until the fit sources land (issue 4).
add_library(tridem_fit INTERFACE)
target_include_directories(tridem_fit INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tridem_fit INTERFACE tridem_trishear Ceres::ceres NLopt::nlopt)
