# The Python module's tests: pytest (Debian's python3-pytest) under the Python the module is
# built for, against this build's module (build/python) and staygo executable. One ctest test
# per file.
file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/test_*.py)
foreach(file ${python_tests})
  get_filename_component(name ${file} NAME_WE)
  string(REPLACE "test_" "python_" test_name ${name})
  add_test(NAME ${test_name}
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file})
  set_tests_properties(${test_name} PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;STAYGO_BINARY=$<TARGET_FILE:staygo>;STAYGO_SOURCE_DIR=${PROJECT_SOURCE_DIR};STAYGO_BUILD_DIR=${CMAKE_BINARY_DIR}"
    TIMEOUT 900)
endforeach()
# test_dqn exits 77 when PyTorch is not installed: reported as skipped.
if(TEST python_dqn)
  set_tests_properties(python_dqn PROPERTIES SKIP_RETURN_CODE 77)
endif()
