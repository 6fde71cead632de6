# pathdeform barn (issue 13) on the command line: bad input exits 2 and names what is wrong;
# two worlds exit 0 with barn.json (per world and summary), barn.png and every world's scenario
# file, which `pathdeform simulate` runs to the same status.
# -DPATHDEFORM=<executable> -DBARN=<folder of BARN worlds> -DWORK=<scratch directory>
file(REMOVE_RECURSE ${WORK})
if(NOT IS_DIRECTORY ${BARN})
  message(STATUS "skipped: ${BARN} not found (../shared beside the checkout)")
  return()
endif()

function(run_barn code_var)
  execute_process(COMMAND ${PATHDEFORM} barn ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out
    ERROR_VARIABLE err)
  set(${code_var} ${rc} PARENT_SCOPE)
  set(last_out "${out}\n${err}" PARENT_SCOPE)
endfunction()

file(MAKE_DIRECTORY ${WORK}/empty)
foreach(case "${WORK}/empty;no world_NNN.json"
             "${BARN};--worlds;5;no task for world 5"
             "${BARN};--speed;5;--speed"
             "${BARN};--robot;${WORK}/no_such.yaml;no_such.yaml")
  list(POP_BACK case expect)
  run_barn(rc ${case} --out ${WORK}/bad)
  if(NOT rc EQUAL 2 OR NOT last_out MATCHES "${expect}")
    message(FATAL_ERROR "barn ${case}: exit ${rc}, expected 2 naming '${expect}'\n${last_out}")
  endif()
endforeach()

run_barn(rc ${BARN} --worlds 10 150 --out ${WORK}/run --quiet)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "barn on worlds 10 and 150: exit ${rc}\n${last_out}")
endif()
foreach(f barn.json barn.png barn.svg worlds/world_010.yaml worlds/world_150.yaml)
  if(NOT EXISTS ${WORK}/run/${f})
    message(FATAL_ERROR "${f} not written\n${last_out}")
  endif()
endforeach()
file(READ ${WORK}/run/barn.json json)
string(JSON worlds GET "${json}" summary worlds)
string(JSON collisions GET "${json}" summary collision_rate)
string(JSON score GET "${json}" summary mean_score)
if(NOT worlds EQUAL 2 OR NOT collisions EQUAL 0 OR score LESS_EQUAL 0)
  message(FATAL_ERROR "barn.json: ${worlds} worlds, collision rate ${collisions}, mean score "
    "${score}\n${json}")
endif()
foreach(i 0 1)
  string(JSON world GET "${json}" worlds ${i} world)
  string(JSON status GET "${json}" worlds ${i} status)
  string(JSON clearance GET "${json}" worlds ${i} min_clearance)
  if(NOT status STREQUAL "goal_reached" OR clearance LESS_EQUAL 0)
    message(FATAL_ERROR "world ${world}: ${status}, min clearance ${clearance}\n${json}")
  endif()
endforeach()
# The scenario written for a world runs the same way with simulate.
execute_process(COMMAND ${PATHDEFORM} simulate ${WORK}/run/worlds/world_010.yaml
  --out ${WORK}/sim --no-figures RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "goal_reached")
  message(FATAL_ERROR "simulate world_010.yaml: exit ${rc}\n${out}\n${err}")
endif()
