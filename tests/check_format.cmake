# Every C++ source of the project is laid out as .clang-format says (run by ctest as `cmake -P`).
#   -DSOURCE_DIR=<the source tree>  -DCLANG_FORMAT=<Debian's clang-format, version 14>
# The sources are those under generator/, runtime/, tests/ and examples/, less the files other
# programs write (tests/bench/sympy/; generated/ is not among the folders).
cmake_minimum_required(VERSION 3.25)
set(files "")
foreach(dir generator runtime tests examples)
  file(GLOB_RECURSE found RELATIVE "${SOURCE_DIR}" "${SOURCE_DIR}/${dir}/*.cpp"
       "${SOURCE_DIR}/${dir}/*.h" "${SOURCE_DIR}/${dir}/*.hpp")
  list(APPEND files ${found})
endforeach()
list(FILTER files EXCLUDE REGEX "^tests/bench/sympy/")
list(LENGTH files count)
if(count LESS 100)
  message(FATAL_ERROR "only ${count} sources found under ${SOURCE_DIR}")
endif()
execute_process(COMMAND "${CLANG_FORMAT}" --dry-run --Werror ${files}
                WORKING_DIRECTORY "${SOURCE_DIR}" RESULT_VARIABLE status ERROR_VARIABLE errors)
if(NOT status EQUAL 0)
  string(REGEX MATCHALL "[^\n]*: error: code should be clang-formatted" lines "${errors}")
  list(REMOVE_DUPLICATES lines)
  string(REPLACE ";" "\n" lines "${lines}")
  message(FATAL_ERROR "sources not laid out as .clang-format says (fix: clang-format -i FILE):\n"
                      "${lines}")
endif()
message(STATUS "${count} sources laid out as .clang-format says")
