# An application outside the staygo build that links the installed library:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/usr   # or the prefix staygo was installed in
#   cmake --build build && ./build/staygo-embed STORE paper 08:00
cmake_minimum_required(VERSION 3.25)
project(staygo_embed LANGUAGES CXX)

find_package(staygo 0.1 REQUIRED)

add_executable(staygo-embed embed.cpp)
target_link_libraries(staygo-embed PRIVATE staygo::staygo)
