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
# qemu-user runs the arm64 programs with Debian's arm64 loader and libraries (libc6:arm64,
# libfmt9:arm64, ... in /lib/aarch64-linux-gnu), as an arm64 Debian machine would. Not with
# `-L /usr/aarch64-linux-gnu`: that takes the loader from the cross toolchain's libc6-arm64-cross
# (Debian 12: 2.36-8) and libc.so.6 from libc6:arm64 (2.36-9+deb12u*), whose loader data differ
# (_rtld_global: 0x11a0 bytes in the one, 0x11a8 in the other), and a forked child then loops
# forever inside glibc's fork() walking the loader's list of thread stacks: every test that
# forks hung.
find_program(STAYGO_QEMU_AARCH64 NAMES qemu-aarch64-static qemu-aarch64)
if(STAYGO_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${STAYGO_QEMU_AARCH64})
endif()
