# The Debian package (CPack's DEB generator): after the README's build,
#   cpack --config build/CPackConfig.cmake -G DEB
# writes staygo_<version>_<arch>.deb holding the staygo command (/usr/bin), libstaygo, its
# headers (/usr/include/staygo) and CMake package (/usr/lib/cmake/staygo), and the embedding
# example (/usr/share/doc/staygo/examples/embed): the install components runtime and
# development; the Python module (component python) is not in it. scripts/build-arm64.sh makes
# the arm64 package with the same rules (docs/companion.md).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME staygo)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "staygo")
set(CPACK_PACKAGE_CONTACT "staygo maintainers <staygo@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "drone stay/go advisor: learns at every POI whether to hover until the result or fly on")
set(CPACK_PACKAGE_DESCRIPTION
    "The staygo command (simulate, advise, fly over MAVLink, record, history) and libstaygo, the\n\
advisor's C++ library with its headers and CMake package (find_package(staygo)), for a\n\
drone's companion computer. The experience store is an SQLite file the package never ships\n\
nor touches, so upgrades keep it (docs/companion.md).")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # staygo_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# A cross build's package is for the target's architecture, not the build machine's
# (dpkg --print-architecture, CPack's default).
if(CMAKE_CROSSCOMPILING)
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
    set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE arm64)
  else()
    message(FATAL_ERROR "staygo packaging: no Debian architecture known for ${CMAKE_SYSTEM_PROCESSOR}")
  endif()
endif()
# The command's and the library's run-time libraries (libfmt9, libsqlite3-0, ...) from
# dpkg-shlibdeps on the binary; and for the library and its CMake package, the -dev packages
# of what its headers include and its objects call (staygoConfig.cmake's find_dependency).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libeigen3-dev, libfmt-dev, libtomlplusplus-dev, libsqlite3-dev, libsqlitecpp-dev, zlib1g-dev, libgeographiclib-dev")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS sqlite3)  # sqlite3 .backup: docs/companion.md
# Only the runtime and development components (not the Python module's absolute site path).
set(CPACK_INSTALL_CMAKE_PROJECTS
    "${CMAKE_BINARY_DIR};staygo;runtime;/" "${CMAKE_BINARY_DIR};staygo;development;/")
set(CPACK_STRIP_FILES ON)  # the command is stripped; CMake never strips a static archive
include(CPack)
