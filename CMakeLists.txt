cmake_minimum_required(VERSION 3.25)
project(Remora VERSION 0.1.0 DESCRIPTION "Model-based control of small underwater vehicles" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(REMORA_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(REMORA_BUILD_TESTS "Build the tests and benchmarks" ON)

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
remora_add_vehicle(micro_auv ${PROJECT_SOURCE_DIR}/generator/vehicles/micro_auv.yaml)
# A second real vehicle, over-actuated (issue 5): built in to the runtime next to the seed.
remora_add_vehicle(bluerov2_heavy ${PROJECT_SOURCE_DIR}/generator/vehicles/bluerov2_heavy.yaml)

add_subdirectory(runtime)

if(REMORA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests)
endif()

# Refresh the committed copy of the seed vehicle's generated code in generated/.
add_custom_target(update_generated
  COMMAND remora-gen "${PROJECT_SOURCE_DIR}/generator/vehicles/micro_auv.yaml"
          --out "${PROJECT_SOURCE_DIR}/generated" --templates "${PROJECT_SOURCE_DIR}/templates"
          --source-root "${PROJECT_SOURCE_DIR}"
  DEPENDS remora-gen
  COMMENT "Refreshing generated/ from generator/vehicles/micro_auv.yaml"
  VERBATIM)

# --- Installation and the CMake package (issue 5) ---
# `cmake --install BUILD --prefix PREFIX` puts in PREFIX:
#   bin/                      remora-gen, remora (they find their data in share/remora/)
#   include/remora/           the runtime headers, vehicle_file.h, yaml_reader.h, and <vehicle>/*.hpp
#                             of the built-in vehicles (the ones remora_runtime links)
#   lib/                      libremora_runtime.a, libremora_vehicle_file.a, lib<vehicle>.a
#   lib/cmake/Remora/         RemoraConfig.cmake, RemoraConfigVersion.cmake, RemoraTargets.cmake,
#                             RemoraAddVehicle.cmake
#   share/remora/templates/   the generator's templates (remora_add_vehicle uses them)
#   share/remora/scenarios/   the paper's scenarios
#   share/remora/vehicles/    the built-in vehicles' files
# A consumer writes find_package(Remora 0.1 REQUIRED), remora_add_vehicle(my_rov my_rov.yaml) and
# links Remora::runtime and my_rov: see examples/consumer. Every installed path is relative to the
# prefix (the package is relocatable).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(REMORA_INSTALL_INCLUDEDIR include/remora)  # = the $<INSTALL_INTERFACE:...> of the targets
set(REMORA_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/remora")
set(REMORA_INSTALL_TEMPLATESDIR "${REMORA_INSTALL_DATADIR}/templates")
set(REMORA_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/Remora")

# The built-in vehicles: the remora_add_vehicle libraries remora_runtime links.
set(REMORA_BUILT_IN_VEHICLES "")
get_target_property(_remora_runtime_links remora_runtime LINK_LIBRARIES)
foreach(_lib IN LISTS _remora_runtime_links)
  if(TARGET "${_lib}")
    get_target_property(_generated_dir "${_lib}" REMORA_GENERATED_DIR)
    if(_generated_dir)
      list(APPEND REMORA_BUILT_IN_VEHICLES "${_lib}")
    endif()
  endif()
endforeach()
foreach(_vehicle IN LISTS REMORA_BUILT_IN_VEHICLES)
  get_target_property(_generated_dir ${_vehicle} REMORA_GENERATED_DIR)
  get_target_property(_vehicle_file ${_vehicle} REMORA_VEHICLE_FILE)
  target_include_directories(${_vehicle} PUBLIC $<INSTALL_INTERFACE:${REMORA_INSTALL_INCLUDEDIR}>)
  install(DIRECTORY "${_generated_dir}/" DESTINATION "${REMORA_INSTALL_INCLUDEDIR}/${_vehicle}"
          FILES_MATCHING PATTERN "*.hpp")
  install(FILES "${_vehicle_file}" DESTINATION "${REMORA_INSTALL_DATADIR}/vehicles")
  add_library(Remora::${_vehicle} ALIAS ${_vehicle})
endforeach()

# Exported as Remora::runtime, Remora::vehicle_file, Remora::<vehicle>, Remora::remora-gen,
# Remora::remora; the same names are aliases in this tree.
set_target_properties(remora_runtime PROPERTIES EXPORT_NAME runtime)
set_target_properties(remora_vehicle_file PROPERTIES EXPORT_NAME vehicle_file)
add_library(Remora::runtime ALIAS remora_runtime)
add_library(Remora::vehicle_file ALIAS remora_vehicle_file)
add_executable(Remora::remora-gen ALIAS remora-gen)
add_executable(Remora::remora ALIAS remora)
install(TARGETS remora_runtime remora_vehicle_file ${REMORA_BUILT_IN_VEHICLES} remora-gen remora
        EXPORT RemoraTargets
        ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
        LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
        RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
install(EXPORT RemoraTargets NAMESPACE Remora:: DESTINATION "${REMORA_INSTALL_CMAKEDIR}")

file(GLOB REMORA_RUNTIME_HEADERS CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/runtime/*.h")
install(FILES ${REMORA_RUNTIME_HEADERS} DESTINATION "${REMORA_INSTALL_INCLUDEDIR}")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/runtime/vehicle_file/include/" DESTINATION include)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/templates/" DESTINATION "${REMORA_INSTALL_TEMPLATESDIR}"
        FILES_MATCHING PATTERN "*.mustache")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/runtime/scenarios/"
        DESTINATION "${REMORA_INSTALL_DATADIR}/scenarios" FILES_MATCHING PATTERN "*.yaml")

configure_package_config_file(cmake/RemoraConfig.cmake.in "${PROJECT_BINARY_DIR}/RemoraConfig.cmake"
  INSTALL_DESTINATION "${REMORA_INSTALL_CMAKEDIR}"
  PATH_VARS REMORA_INSTALL_TEMPLATESDIR REMORA_INSTALL_DATADIR)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/RemoraConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMajorVersion)
install(FILES "${PROJECT_BINARY_DIR}/RemoraConfig.cmake"
              "${PROJECT_BINARY_DIR}/RemoraConfigVersion.cmake"
              "${PROJECT_SOURCE_DIR}/cmake/RemoraAddVehicle.cmake"
        DESTINATION "${REMORA_INSTALL_CMAKEDIR}")
