# libstaygo: the library an application on the companion computer links (README.md here). One
# static archive of the objects the modules below are already built from (nothing is compiled
# twice), the headers under include/staygo/ with the umbrella <staygo/staygo.hpp>, and the CMake
# package staygo (find_package(staygo) -> staygo::staygo) in lib/cmake/staygo/.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The advisor and what it is made of, in dependency order (the modules advisor's link line
# names, and theirs).
set(STAYGO_LIBRARY_MODULES core flight mission world learning policies sim storage advisor)
set(library_objects)
foreach(module ${STAYGO_LIBRARY_MODULES})
  list(APPEND library_objects $<TARGET_OBJECTS:staygo_${module}>)
endforeach()
add_library(staygo_library STATIC ${library_objects})
add_library(staygo::staygo ALIAS staygo_library)
set_target_properties(staygo_library PROPERTIES OUTPUT_NAME staygo EXPORT_NAME staygo
                                                LINKER_LANGUAGE CXX)
target_compile_features(staygo_library INTERFACE cxx_std_20)
# <staygo/staygo.hpp> from include/, and the headers it includes ("advisor/advisor.hpp", ...)
# from include/staygo/, as inside the source tree (src/).
target_include_directories(
  staygo_library INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/staygo>)
# Eigen: the learning headers the advisor's include (header only). The rest: what the objects
# call, for the application's link line (a static archive brings no dependencies of its own).
# GeographicLib has no CMake package on Debian: -lGeographicLib from libgeographiclib-dev.
target_link_libraries(
  staygo_library
  PUBLIC Eigen3::Eigen
  PRIVATE fmt::fmt tomlplusplus::tomlplusplus SQLiteCpp SQLite::SQLite3 ZLIB::ZLIB
          Threads::Threads $<BUILD_INTERFACE:${GeographicLib_LIBRARIES}>
          $<INSTALL_INTERFACE:GeographicLib>)

# Installed: the command (component runtime) and the library, headers and CMake package
# (component development). The Python module installs itself (component python, src/python).
install(TARGETS staygo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(TARGETS staygo_library EXPORT staygoTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development)
install(FILES staygo.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/staygo COMPONENT development)
# Every header of the library's modules (the umbrella's includes and theirs).
foreach(module ${STAYGO_LIBRARY_MODULES})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/${module}/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/staygo/${module} COMPONENT development
          FILES_MATCHING PATTERN "*.hpp")
endforeach()

set(STAYGO_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/staygo)
install(EXPORT staygoTargets NAMESPACE staygo:: DESTINATION ${STAYGO_CMAKE_DIR}
        COMPONENT development)
configure_package_config_file(staygoConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/staygoConfig.cmake
                              INSTALL_DESTINATION ${STAYGO_CMAKE_DIR})
# 0.x: a minor version may change the API, so only the same major.minor is compatible.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/staygoConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/staygoConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/staygoConfigVersion.cmake
        DESTINATION ${STAYGO_CMAKE_DIR} COMPONENT development)

# The embedding example, as an application builds it: from the installed package.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/embed/
        DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples/embed COMPONENT development)

# `staygo companion`'s systemd unit and example configuration, once they are in the tree
# (docs/companion.md, "The service"): the unit where Debian packages put units
# (/usr/lib/systemd/system with the package's prefix /usr), the configuration as an example
# (the operator copies it to /etc/staygo/ and edits it; a packaged /etc file would be a conffile).
file(GLOB staygo_units CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/config/companion/*.service
     ${PROJECT_SOURCE_DIR}/config/systemd/*.service)
file(GLOB staygo_companion_examples CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/config/companion/*.toml
     ${PROJECT_SOURCE_DIR}/config/companion/*.conf ${PROJECT_SOURCE_DIR}/config/systemd/*.toml)
if(staygo_units)
  install(FILES ${staygo_units} DESTINATION lib/systemd/system COMPONENT runtime)
endif()
if(staygo_companion_examples)
  install(FILES ${staygo_companion_examples} DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples/companion
          COMPONENT runtime)
endif()
