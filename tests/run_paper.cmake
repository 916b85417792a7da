# The ctest fixture paper_run (cmake -P): one `remora paper --no-figures` run into a fresh folder,
# read by the tests that require the fixture (its paper.md, seed_study.csv, CSV and JSON).
#   -DREMORA=<the remora executable>  -DWORK=<the output folder>
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE "${WORK}")
execute_process(COMMAND "${REMORA}" paper --out "${WORK}" --quiet --no-figures
                RESULT_VARIABLE status OUTPUT_QUIET ERROR_VARIABLE errors)
if(NOT status EQUAL 0 OR NOT EXISTS "${WORK}/paper.md" OR NOT EXISTS "${WORK}/seed_study.csv")
  message(FATAL_ERROR "remora paper failed (${status}):\n${errors}")
endif()
message(STATUS "remora paper wrote ${WORK}")
