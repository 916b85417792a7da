# The Python module `remora` (pybind11): the built-in vehicles' generated models and the runner,
# NumPy in and out (docs/python.md). Built into ${PROJECT_BINARY_DIR}/python/remora (import it
# with PYTHONPATH=build/python); installed into PREFIX/${REMORA_INSTALL_PYTHONDIR}/remora.
#
# The interpreter is Debian's /usr/bin/python3 by default (it has Debian's NumPy and pybind11; a
# `python3` earlier on PATH, e.g. pyenv's, may not): REMORA_PYTHON chooses another.
set(REMORA_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python interpreter of the remora module")
set(REMORA_INSTALL_PYTHONDIR "lib/python3/dist-packages" CACHE STRING
    "Where `cmake --install` puts the remora Python package, relative to the prefix")
set(Python_EXECUTABLE "${REMORA_PYTHON}")
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

# Every built-in vehicle, from the CMake list (no second list of names to keep in step).
set(_includes "")
set(_entries "")
foreach(_vehicle IN LISTS REMORA_BUILT_IN_VEHICLES)
  string(APPEND _includes "#include \"${_vehicle}/model.hpp\"\n")
  string(APPEND _entries " X(remora::${_vehicle}::Model)")
endforeach()
file(GENERATE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/remora_python_vehicles.h" CONTENT
"// Written by runtime/python/CMakeLists.txt from REMORA_BUILT_IN_VEHICLES.
#pragma once
${_includes}#define REMORA_PYTHON_VEHICLES(X)${_entries}
")

set(_package_dir "${PROJECT_BINARY_DIR}/python/remora")
pybind11_add_module(remora_python MODULE NO_EXTRAS remora_module.cpp)  # no LTO: faster builds
set_target_properties(remora_python PROPERTIES OUTPUT_NAME _remora
                      LIBRARY_OUTPUT_DIRECTORY "${_package_dir}")
target_include_directories(remora_python PRIVATE "${CMAKE_CURRENT_BINARY_DIR}")
target_compile_definitions(remora_python PRIVATE REMORA_VERSION="${PROJECT_VERSION}"
  REMORA_SOURCE_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/runtime/app/scenarios")
target_link_libraries(remora_python PRIVATE remora_app ${REMORA_BUILT_IN_VEHICLES} yaml-cpp
                                            remora_warnings)
# Linked into a shared object: the static libraries must be position independent.
set_target_properties(${REMORA_BUILT_IN_VEHICLES} PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The pure-Python part, beside the compiled one (copied again whenever it changes).
configure_file(remora/__init__.py "${_package_dir}/__init__.py" COPYONLY)

install(TARGETS remora_python LIBRARY DESTINATION "${REMORA_INSTALL_PYTHONDIR}/remora")
install(FILES remora/__init__.py DESTINATION "${REMORA_INSTALL_PYTHONDIR}/remora")
