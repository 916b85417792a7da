# Writes docs/reproduction.md from a `remora paper` run (cmake -P; the `reproduction` target and
# the test `reproduction_is_up_to_date` use it):
#   -DREMORA=<the remora executable>  -DWORK=<scratch folder>  -DOUTPUT=<the Markdown file>
# or, instead of REMORA and WORK, -DPAPER_MD=<the paper.md of a run already made>.
# The page is the run's paper.md under a banner that says how it was made; it is written to a
# temporary file and renamed, so a failed run leaves the old page whole.
cmake_minimum_required(VERSION 3.25)
set(required OUTPUT REMORA WORK)
if(DEFINED PAPER_MD)
  set(required OUTPUT)
endif()
foreach(var ${required})
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "WriteReproduction.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT DEFINED PAPER_MD)
  file(REMOVE_RECURSE "${WORK}")
  execute_process(COMMAND "${REMORA}" paper --out "${WORK}" --quiet --no-figures
                  RESULT_VARIABLE status OUTPUT_QUIET ERROR_VARIABLE errors)
  if(NOT status EQUAL 0 OR NOT EXISTS "${WORK}/paper.md")
    message(FATAL_ERROR "remora paper failed (${status}):\n${errors}")
  endif()
  set(PAPER_MD "${WORK}/paper.md")
endif()
if(NOT EXISTS "${PAPER_MD}")
  message(FATAL_ERROR "${PAPER_MD} is missing")
endif()
file(READ "${PAPER_MD}" results)
set(banner [=[
<!-- GENERATED FILE: do not edit by hand. Written by `remora paper` through
     `cmake --build build --target reproduction` (cmake/WriteReproduction.cmake); the test
     reproduction_is_up_to_date fails when it differs from a new run. -->
# Reproduction of the paper: what `remora paper` measures

Every number below was computed by `./build/runtime/remora paper` on the built-in micro-AUV
(runtime/app/scenarios/S1a, S1b, S2, S3 at the files' seed, then the seed study). Run it again to
see the same tables, with the figures and `report.html`; the interpretation is in
[closed-loop.md](closed-loop.md).

]=])
file(WRITE "${OUTPUT}.tmp" "${banner}${results}")
file(RENAME "${OUTPUT}.tmp" "${OUTPUT}")
