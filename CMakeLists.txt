cmake_minimum_required(VERSION 3.25)
project(Remora VERSION 0.1.0 DESCRIPTION "Model-based control of small underwater vehicles" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)  # install folders, before any subdirectory uses them

option(REMORA_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(REMORA_BUILD_TESTS "Build the tests and benchmarks" ON)
option(REMORA_BUILD_BENCHMARKS "Build the benchmarks (with the tests)" ON)
set(REMORA_SANITIZE "" CACHE STRING
    "Sanitizers for every Remora target, e.g. address,undefined (empty: none); docs/hardening.md")
option(REMORA_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; docs/hardening.md)" OFF)

# Sanitizers: every target of this project (the generator run at build time, the generated
# models, the libraries, the application, the tests); imported libraries are not rebuilt.
# Findings abort (no recovery), so any report fails the build step or the test that triggers it.
if(REMORA_SANITIZE)
  add_compile_options(-fsanitize=${REMORA_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${REMORA_SANITIZE})
endif()
if(REMORA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "REMORA_FUZZ=ON needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage instrumentation for libFuzzer only where the fuzzed readers are (below, after their
  # targets exist); the fuzz targets link -fsanitize=fuzzer.
endif()

# Warnings for every Remora target (not for imported ones).
add_library(remora_warnings INTERFACE)
target_compile_options(remora_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${REMORA_WERROR}>:-Werror>)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac>=1.7)
find_path(MUSTACHE_INCLUDE_DIR kainjow/mustache.hpp REQUIRED)

add_subdirectory(generator)

# remora_add_vehicle(NAME FILE): generate and build the model of a vehicle file.
include(cmake/RemoraAddVehicle.cmake)
# The built-in vehicles, each generated from generator/vehicles/<name>.yaml and linked into the
# application (which finds them through runtime/app/src/vehicle_registry.cpp).
set(REMORA_BUILT_IN_VEHICLES micro_auv bluerov2_heavy)
foreach(_vehicle IN LISTS REMORA_BUILT_IN_VEHICLES)
  remora_add_vehicle(${_vehicle} ${PROJECT_SOURCE_DIR}/generator/vehicles/${_vehicle}.yaml)
endforeach()

add_subdirectory(runtime)

if(REMORA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  if(REMORA_BUILD_BENCHMARKS)
    find_package(benchmark REQUIRED)
  endif()
  add_subdirectory(tests)
endif()
if(REMORA_FUZZ)
  # libFuzzer's coverage (comparisons, edges) in the readers' code: the vehicle-file library, the
  # scenario reader, the dynamics line reader and the campaign folder's reader. Not in the model, the plant or the
  # controllers: straight-line arithmetic that guides no fuzzing there, and that the coverage
  # hooks would slow down for the whole sanitizer suite, which runs in the same build.
  target_compile_options(remora_vehicle_file PRIVATE -fsanitize=fuzzer-no-link)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/runtime/app/src/scenario.cpp
                              ${PROJECT_SOURCE_DIR}/runtime/app/src/dynamics_command.cpp
                              ${PROJECT_SOURCE_DIR}/runtime/app/src/campaign.cpp
                              TARGET_DIRECTORY remora_app
                              PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
  add_subdirectory(tests/fuzz)
endif()

# Refresh the committed copy of the seed vehicle's generated code in generated/.
add_custom_target(update_generated
  COMMAND remora-gen "${PROJECT_SOURCE_DIR}/generator/vehicles/micro_auv.yaml"
          --out "${PROJECT_SOURCE_DIR}/generated" --templates "${PROJECT_SOURCE_DIR}/templates"
          --source-root "${PROJECT_SOURCE_DIR}"
  DEPENDS remora-gen
  COMMENT "Refreshing generated/ from generator/vehicles/micro_auv.yaml"
  VERBATIM)

# Refresh docs/reproduction.md from a `remora paper` run (the test reproduction_is_up_to_date
# checks it).
add_custom_target(reproduction
  COMMAND ${CMAKE_COMMAND} -DREMORA=$<TARGET_FILE:remora> -DWORK=${PROJECT_BINARY_DIR}/reproduction
          -DOUTPUT=${PROJECT_SOURCE_DIR}/docs/reproduction.md
          -P ${PROJECT_SOURCE_DIR}/cmake/WriteReproduction.cmake
  DEPENDS remora
  COMMENT "Refreshing docs/reproduction.md from remora paper"
  VERBATIM)

# Refresh docs/measurements.md from a run of the benchmark programs (tests/bench/measurements.py:
# 5 interleaved repetitions of each, medians, same-run ratios, the targets, the machine and its
# load). It refuses a Debug or sanitizer build; configure -DCMAKE_BUILD_TYPE=Release.
if(REMORA_BUILD_TESTS AND REMORA_BUILD_BENCHMARKS)
  add_custom_target(measurements
    COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/bench/measurements.py run
            --bench-dir $<TARGET_FILE_DIR:remora_bench> --source-dir ${PROJECT_SOURCE_DIR}
            --work ${PROJECT_BINARY_DIR}/measurements --out ${PROJECT_SOURCE_DIR}/docs/measurements.md
            --build-type=$<CONFIG> --sanitize=${REMORA_SANITIZE}
            "--compiler=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
    DEPENDS remora_bench remora_bench_sympy remora_bench_loop remora_bench_campaign remora_bench_simd
            remora_bench_simd_avx512
    COMMENT "Refreshing docs/measurements.md from the benchmarks (a few minutes)"
    USES_TERMINAL
    VERBATIM)
endif()

# --- Installation and the CMake package ---
# `cmake --install BUILD --prefix PREFIX` puts in PREFIX:
#   bin/                      remora-gen, remora (they find their data in share/remora/)
#   include/remora/control/   the control library's headers: the only installed headers
#   lib/                      libremora_control.a
#   lib/cmake/Remora/         RemoraConfig.cmake, RemoraConfigVersion.cmake, RemoraTargets.cmake,
#                             RemoraAddVehicle.cmake
#   share/remora/templates/   the generator's templates (remora_add_vehicle uses them)
#   share/remora/scenarios/   the paper's scenarios
#   share/remora/plots/       the gnuplot scripts of `remora run --plot` and `remora paper`
#   share/remora/vehicles/    the built-in vehicles' files
#   lib/python3/dist-packages/remora/  the Python module (runtime/python; REMORA_INSTALL_PYTHONDIR)
# A consumer writes find_package(Remora 0.1 REQUIRED), remora_add_vehicle(my_rov my_rov.yaml) and
# links Remora::control and my_rov: see examples/consumer. Every installed path is relative to the
# prefix (the package is relocatable).
include(CMakePackageConfigHelpers)
set(REMORA_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/remora")
set(REMORA_INSTALL_TEMPLATESDIR "${REMORA_INSTALL_DATADIR}/templates")
set(REMORA_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/Remora")

# Exported as Remora::control, Remora::remora-gen and Remora::remora; the same names are aliases
# in this tree.
add_executable(Remora::remora-gen ALIAS remora-gen)
add_executable(Remora::remora ALIAS remora)
install(TARGETS remora_control remora-gen remora
        EXPORT RemoraTargets
        ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
        LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
        RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
install(EXPORT RemoraTargets NAMESPACE Remora:: DESTINATION "${REMORA_INSTALL_CMAKEDIR}")

install(DIRECTORY "${PROJECT_SOURCE_DIR}/runtime/control/include/remora"
        DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}" FILES_MATCHING PATTERN "*.h")
# The generator's templates; the report's (templates/report/) are embedded in `remora`.
install(DIRECTORY "${PROJECT_SOURCE_DIR}/templates/" DESTINATION "${REMORA_INSTALL_TEMPLATESDIR}"
        FILES_MATCHING PATTERN "*.mustache" PATTERN "report" EXCLUDE)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/runtime/app/scenarios/"
        DESTINATION "${REMORA_INSTALL_DATADIR}/scenarios" FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/runtime/app/plots/"
        DESTINATION "${REMORA_INSTALL_DATADIR}/plots" FILES_MATCHING PATTERN "*.gp")
list(TRANSFORM REMORA_BUILT_IN_VEHICLES PREPEND "${PROJECT_SOURCE_DIR}/generator/vehicles/"
     OUTPUT_VARIABLE _vehicle_files)
list(TRANSFORM _vehicle_files APPEND ".yaml")
install(FILES ${_vehicle_files} DESTINATION "${REMORA_INSTALL_DATADIR}/vehicles")

configure_package_config_file(cmake/RemoraConfig.cmake.in "${PROJECT_BINARY_DIR}/RemoraConfig.cmake"
  INSTALL_DESTINATION "${REMORA_INSTALL_CMAKEDIR}"
  PATH_VARS REMORA_INSTALL_TEMPLATESDIR REMORA_INSTALL_DATADIR)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/RemoraConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMajorVersion)
install(FILES "${PROJECT_BINARY_DIR}/RemoraConfig.cmake"
              "${PROJECT_BINARY_DIR}/RemoraConfigVersion.cmake"
              "${PROJECT_SOURCE_DIR}/cmake/RemoraAddVehicle.cmake"
        DESTINATION "${REMORA_INSTALL_CMAKEDIR}")
