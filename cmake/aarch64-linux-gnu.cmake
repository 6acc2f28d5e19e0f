# Cross-building for arm64 (aarch64) Debian with Debian's cross toolchain and multiarch
# libraries: g++-aarch64-linux-gnu, and the :arm64 -dev packages in /usr/lib/aarch64-linux-gnu
# (dpkg --add-architecture arm64). scripts/build-arm64.sh installs them and uses this file:
#   cmake -S . -B build-arm64 -DCMAKE_TOOLCHAIN_FILE=cmake/aarch64-linux-gnu.cmake
# Tests and the programs a build runs go through qemu-user (CMAKE_CROSSCOMPILING_EMULATOR).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(PKG_CONFIG_EXECUTABLE aarch64-linux-gnu-pkg-config)
# GCC's notes on aarch64 that std::pair's parameter passing changed in GCC 10.1 (-Wpsabi): about
# linking with objects built by GCC < 10, which this build has none of.
set(CMAKE_CXX_FLAGS_INIT -Wno-psabi)
# qemu-user runs the arm64 programs: the cross toolchain's C library as the loader's root, the
# multiarch libraries (libfmt9:arm64, ...) found there or in /usr/lib/aarch64-linux-gnu.
find_program(STAYGO_QEMU_AARCH64 NAMES qemu-aarch64-static qemu-aarch64)
if(STAYGO_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${STAYGO_QEMU_AARCH64} -L /usr/aarch64-linux-gnu)
endif()
