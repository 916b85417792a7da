# Fails when docs/reproduction.md is not what `remora paper` computes now (cmake -P):
#   -DREMORA=<remora>  -DWORK=<scratch folder>  -DCOMMITTED=<docs/reproduction.md>
#   [-DDRAWS=N]  fewer campaign draws than the page's 8 (the sanitizer build, where the whole
#                page's run is the suite's longest test): the same `remora paper` code paths run,
#                and the sections of the runs at the scenario files' seeds (Table 3, the
#                observations, every run), which do not depend on the draws, must equal the
#                committed page's
cmake_minimum_required(VERSION 3.25)
set(fresh "${WORK}/reproduction.md")
set(draws_option)
if(DEFINED DRAWS)
  set(draws_option -DDRAWS=${DRAWS})
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -DREMORA=${REMORA} -DWORK=${WORK}/run -DOUTPUT=${fresh}
                        ${draws_option}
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
if(DEFINED DRAWS)
  # The sections at the files' seeds: from Table 3's heading to the campaign's, which names the
  # draws, and the every-run table after it. The summary first and the campaign section depend
  # on the draws.
  foreach(page committed now)
    string(FIND "${${page}}" "\n## Table 3 — " first)
    string(FIND "${${page}}" "\n## Campaign: " campaign)
    string(FIND "${${page}}" "\n## Every run " runs)
    if(first EQUAL -1 OR campaign EQUAL -1 OR runs EQUAL -1 OR campaign LESS first OR
       runs LESS campaign)
      message(FATAL_ERROR "the ${page} page has not the sections '## Table 3 — ', "
                          "'## Campaign: ', '## Every run ' in that order")
    endif()
    math(EXPR length "${campaign} - ${first}")
    string(SUBSTRING "${${page}}" ${first} ${length} seed_sections)
    string(SUBSTRING "${${page}}" ${runs} -1 every_run)
    set(${page} "${seed_sections}${every_run}")
  endforeach()
  if(NOT committed STREQUAL now)
    file(WRITE "${WORK}/committed_seed_sections.md" "${committed}")
    file(WRITE "${WORK}/fresh_seed_sections.md" "${now}")
    execute_process(COMMAND diff -u "${WORK}/committed_seed_sections.md"
                            "${WORK}/fresh_seed_sections.md")
    message(FATAL_ERROR "${COMMITTED} is out of date before its campaign section (diff above): "
                        "a new remora paper run computes other results at the files' seeds. "
                        "Refresh it with: cmake --build build --target reproduction")
  endif()
  message(STATUS "${COMMITTED} is what remora paper computes at the files' seeds "
                 "(campaign: ${DRAWS} draws, not compared)")
  return()
endif()
if(NOT committed STREQUAL now)
  execute_process(COMMAND diff -u "${COMMITTED}" "${fresh}")
  message(FATAL_ERROR "${COMMITTED} is out of date (diff above): a new remora paper run computes "
                      "other results. Refresh it with: cmake --build build --target reproduction")
endif()
message(STATUS "${COMMITTED} is what remora paper computes")
