# Writes docs/reproduction.md from a `remora paper` run (cmake -P; the `reproduction` target and
# the test `reproduction_is_up_to_date` use it):
#   -DREMORA=<the remora executable>  -DWORK=<scratch folder>  -DOUTPUT=<the Markdown file>
# The page is the run's paper.md under a banner that says how it was made; it is written to a
# temporary file and renamed, so a failed run leaves the old page whole.
cmake_minimum_required(VERSION 3.25)
foreach(var REMORA WORK OUTPUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "WriteReproduction.cmake: -D${var}=... is required")
  endif()
endforeach()
file(REMOVE_RECURSE "${WORK}")
# The campaign part uses 8 draws per scenario and reading (remora paper's default is 256), so
# that the test stays fast; the page says so. -DDRAWS=N writes the same page with N draws (the
# sanitizer build's check, tests/check_reproduction.cmake).
set(draws 8)
if(DEFINED DRAWS)
  set(draws ${DRAWS})
endif()
execute_process(COMMAND "${REMORA}" paper --out "${WORK}" --quiet --no-figures --draws ${draws}
                RESULT_VARIABLE status OUTPUT_QUIET ERROR_VARIABLE errors)
if(NOT status EQUAL 0 OR NOT EXISTS "${WORK}/paper.md")
  message(FATAL_ERROR "remora paper failed (${status}):\n${errors}")
endif()
file(READ "${WORK}/paper.md" results)
string(CONFIGURE [=[
<!-- GENERATED FILE: do not edit by hand. Written by `remora paper --draws @draws@` through
     `cmake --build build --target reproduction` (cmake/WriteReproduction.cmake); the test
     reproduction_is_up_to_date fails when it differs from a new run. -->
# Reproduction of the paper: what `remora paper` measures

Every number below was computed by `./build/runtime/remora paper --draws @draws@` on the built-in
micro-AUV (runtime/app/scenarios/S1a, S1b, S2, S3 at the files' seed in the files' reading of the
±15 % and in the others, then a campaign of @draws@ draws per perturbed scenario in the
per_parameter reading and as many in the uniform one). This page uses @draws@ draws so that the
test that checks it stays fast; `remora paper` runs 256 per_parameter and 32 uniform draws by
default (`--draws N`, `--uniform-draws N`), with narrower intervals. Run it again to see the same tables, with the figures,
`report.html` and the campaign files in `campaign/`; the interpretation is in
[closed-loop.md](closed-loop.md) and [campaign.md](campaign.md).

]=] banner @ONLY)
file(WRITE "${OUTPUT}.tmp" "${banner}${results}")
file(RENAME "${OUTPUT}.tmp" "${OUTPUT}")
