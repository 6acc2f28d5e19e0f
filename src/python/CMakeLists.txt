# The Python module: the C++ extension _staygo (bindings of the same library functions the
# staygo command calls) inside the package staygo (python/staygo/*.py), laid out in
# build/python so that PYTHONPATH=build/python imports it; `cmake --install` puts the package
# in the system Python's site-packages.
pybind11_add_module(_staygo NO_EXTRAS module.cpp options.cpp python_policy.cpp env_core.cpp
                    env_bindings.cpp)
target_link_libraries(_staygo PRIVATE staygo_cli_options staygo_benchmark staygo_report
                      staygo_experiments staygo_app staygo_advisor staygo_storage staygo_sim
                      staygo_policies staygo_world staygo_mission staygo_core fmt::fmt
                      nlohmann_json::nlohmann_json)
target_include_directories(_staygo PRIVATE ${PROJECT_SOURCE_DIR}/src)
set_target_properties(_staygo PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/staygo
                      CXX_VISIBILITY_PRESET hidden)
staygo_warnings(_staygo)

# The package's Python files, copied beside the extension.
file(GLOB staygo_py CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/staygo/*.py)
set(staygo_py_out)
foreach(f ${staygo_py})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/python/staygo/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f}
                             ${CMAKE_BINARY_DIR}/python/staygo/${name}
                     DEPENDS ${f})
  list(APPEND staygo_py_out ${CMAKE_BINARY_DIR}/python/staygo/${name})
endforeach()
add_custom_target(staygo_python ALL DEPENDS _staygo ${staygo_py_out})

execute_process(COMMAND ${Python_EXECUTABLE} -c "import site; print(site.getsitepackages()[0])"
                OUTPUT_VARIABLE staygo_site OUTPUT_STRIP_TRAILING_WHITESPACE)
# Under the install prefix (the default /usr/local: /usr/local/lib/python3.N/dist-packages, on
# Debian's python3 path), relative to it, so that `cmake --install build --prefix P` keeps the
# package under P as well.
file(RELATIVE_PATH staygo_site_relative "${CMAKE_INSTALL_PREFIX}" "${staygo_site}")
if(NOT staygo_site_relative MATCHES "^\\.\\.")
  set(staygo_site "${staygo_site_relative}")
endif()
set(STAYGO_PYTHON_INSTALL_DIR "${staygo_site}" CACHE PATH
    "Where cmake --install puts the staygo package (the system Python's site-packages)")
install(TARGETS _staygo LIBRARY DESTINATION ${STAYGO_PYTHON_INSTALL_DIR}/staygo COMPONENT python)
install(FILES ${staygo_py} DESTINATION ${STAYGO_PYTHON_INSTALL_DIR}/staygo COMPONENT python)
