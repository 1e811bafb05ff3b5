# The Python module's tests (pytest, one ctest test per file) and the field-workflow notebook
# executed headless (jupyter nbconvert). PYTHONPATH points at the build tree's package
# (apps/python); each exits 77 (ctest: skipped, with its message) where pytest/NumPy or
# nbconvert/ipykernel is absent.
set(python_env
    "PYTHONPATH=${PROJECT_BINARY_DIR}/apps/python"
    "TRIDEM_EXE=$<TARGET_FILE:tridem>"
    "TRIDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "TRIDEM_ASSEMBLY_CACHE=${CMAKE_CURRENT_BINARY_DIR}/assemblies"
    "OMP_NUM_THREADS=1")
file(GLOB python_tests RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS test_*.py)
foreach(test_file ${python_tests})
  add_test(NAME "python: ${test_file}"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_pytest.sh ${Python3_EXECUTABLE}
                   ${CMAKE_CURRENT_SOURCE_DIR}/${test_file}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties("python: ${test_file}" PROPERTIES ENVIRONMENT "${python_env}"
                       LABELS python SKIP_RETURN_CODE 77 TIMEOUT 600)
endforeach()
add_test(NAME "python: docs/examples/field-workflow.ipynb runs headless (jupyter nbconvert)"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_notebook.sh ${Python3_EXECUTABLE}
                 ${PROJECT_SOURCE_DIR}/docs/examples/field-workflow.ipynb
                 ${CMAKE_CURRENT_BINARY_DIR}/notebook)
set_tests_properties("python: docs/examples/field-workflow.ipynb runs headless (jupyter nbconvert)"
                     PROPERTIES ENVIRONMENT "${python_env}" LABELS "python;notebook"
                     SKIP_RETURN_CODE 77 TIMEOUT 600)
