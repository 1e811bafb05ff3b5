# One Catch2 executable per module, mirroring the source tree. Tests tagged [.slow] are hidden
# from the default run; ctest registers them with the label "slow" (run with: ctest -L slow).
include(Catch)

add_library(tridem_catch_main STATIC catch_main.cpp)
target_link_libraries(tridem_catch_main PUBLIC Catch2::Catch2)

# tridem_add_test(<name> SOURCES ... LIBS ...)
function(tridem_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE tridem_catch_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE
    TRIDEM_EXE="$<TARGET_FILE:tridem>"
    TRIDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} tridem)
  # catch_discover_tests splits a test name at ';' (a CMake list), and the halves then match no
  # test case: ctest would pass them without running anything. Refuse such names here.
  foreach(source ${T_SOURCES})
    file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/${source} cases REGEX "TEST_CASE\\(\"[^\"]*;")
    if(cases)
      message(FATAL_ERROR "${source}: a TEST_CASE name holds ';', which ctest cannot run: ${cases}")
    endif()
  endforeach()
  catch_discover_tests(${name} TEST_SPEC "~[slow]" PROPERTIES TIMEOUT 600)
  catch_discover_tests(${name} TEST_SPEC "[slow]" TEST_PREFIX "slow:" PROPERTIES LABELS slow TIMEOUT 7200)
endfunction()

foreach(module trishear dem fit apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# The Python module's pytest files and the notebook (tests/python), when the module is built.
if(TRIDEM_HAVE_PYTHON)
  add_subdirectory(python)
else()
  message(STATUS "Python tests skipped: the Python module tridem is not built")
endif()
