# An out-of-tree project that uses an installed Remora: it generates the model of its
# own vehicle (my_rov.yaml) at build time and closes a control loop on it.
#
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<Remora's install prefix>
#   cmake --build build && ./build/surge_hold
cmake_minimum_required(VERSION 3.25)
project(remora_consumer LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Remora 0.1 REQUIRED)

# Runs Remora::remora-gen on my_rov.yaml at build time: library my_rov, headers my_rov/*.hpp,
# namespace remora::my_rov.
remora_add_vehicle(my_rov my_rov.yaml)

add_executable(surge_hold main.cpp)
target_link_libraries(surge_hold PRIVATE Remora::control my_rov)

enable_testing()
add_test(NAME surge_hold COMMAND surge_hold)
