# Fails when docs/reproduction.md is not what `remora paper` computes now (cmake -P):
#   -DPAPER_MD=<the paper.md of a remora paper run (the fixture paper_run)>
#   -DWORK=<scratch folder>  -DCOMMITTED=<docs/reproduction.md>
cmake_minimum_required(VERSION 3.25)
file(MAKE_DIRECTORY "${WORK}")
set(fresh "${WORK}/reproduction.md")
execute_process(COMMAND ${CMAKE_COMMAND} -DPAPER_MD=${PAPER_MD} -DOUTPUT=${fresh}
                        -P ${CMAKE_CURRENT_LIST_DIR}/../cmake/WriteReproduction.cmake
                RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "could not write ${fresh}")
endif()
if(NOT EXISTS "${COMMITTED}")
  message(FATAL_ERROR "${COMMITTED} is missing: cmake --build build --target reproduction")
endif()
file(READ "${COMMITTED}" committed)
file(READ "${fresh}" now)
if(NOT committed STREQUAL now)
  execute_process(COMMAND diff -u "${COMMITTED}" "${fresh}")
  message(FATAL_ERROR "${COMMITTED} is out of date (diff above): a new remora paper run computes "
                      "other results. Refresh it with: cmake --build build --target reproduction")
endif()
message(STATUS "${COMMITTED} is what remora paper computes")
