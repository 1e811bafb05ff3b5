# The Python package tridem: the extension tridem._core (pybind11) and the package's Python files,
# laid out in ${CMAKE_CURRENT_BINARY_DIR} as they are installed, so that
#     PYTHONPATH=build/apps/python /usr/bin/python3 -c "import tridem"
# imports it from the build tree; `cmake --install build` copies it to TRIDEM_PYTHON_INSTALL_DIR.
pybind11_add_module(tridem_python MODULE NO_EXTRAS
  module.cpp trishear_bindings.cpp fit_bindings.cpp run_bindings.cpp simulate_bindings.cpp)
set_target_properties(tridem_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tridem)
target_link_libraries(tridem_python PRIVATE tridem_app)
# The static libraries' symbols stay inside the module (none exported to other extensions).
target_link_options(tridem_python PRIVATE -Wl,--exclude-libs,ALL)

set(tridem_python_files __init__.py trishear.py fit.py run.py)
foreach(file ${tridem_python_files})
  configure_file(tridem/${file} ${CMAKE_CURRENT_BINARY_DIR}/tridem/${file} COPYONLY)
endforeach()

# Debian's layout: <prefix>/lib/python3/dist-packages (on /usr/bin/python3's path for the prefixes
# /usr and /usr/local); elsewhere <prefix>/lib/pythonX.Y/site-packages.
if(Python3_SITEARCH MATCHES "dist-packages")
  set(python_dir_default lib/python3/dist-packages)
else()
  set(python_dir_default lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages)
endif()
set(TRIDEM_PYTHON_INSTALL_DIR ${python_dir_default} CACHE STRING
    "Where `cmake --install` puts the package tridem (relative: under CMAKE_INSTALL_PREFIX)")
install(TARGETS tridem_python LIBRARY DESTINATION ${TRIDEM_PYTHON_INSTALL_DIR}/tridem)
list(TRANSFORM tridem_python_files PREPEND tridem/)
install(FILES ${tridem_python_files} DESTINATION ${TRIDEM_PYTHON_INSTALL_DIR}/tridem)
