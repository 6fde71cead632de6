# ctest test determinism:
#   cmake -DPATHDEFORM=<exe> -DWORK=<scratch> -DSOURCE=<repository> -P determinism.cmake
# Runs deform, plan, simulate, demo and demo --static twice on the same input and checks that
# result.json / trace.json are byte-identical once the wall-clock fields are blanked. Those
# fields are exactly: "compute_time" (result.json; trace.json metrics and every entry of
# deformations) and "planning_time" (plan result.json; trace.json planning). Nothing else in
# the files may depend on the clock or on the run.

foreach(var PATHDEFORM WORK SOURCE)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "determinism.cmake: -D${var}=... is required")
  endif()
endforeach()
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(failures 0)

# The document with every timing field's value replaced by "T".
function(normalised file out_var)
  file(READ "${file}" text)
  string(REGEX REPLACE "\"(compute_time|planning_time)\":[-+0-9.eE]+" "\"\\1\":T" text "${text}")
  set(${out_var} "${text}" PARENT_SCOPE)
endfunction()

# Runs `pathdeform <args> --out <dir>` twice and compares `file` of both runs.
function(check_twice name file)
  foreach(run a b)
    set(out "${WORK}/${name}_${run}")
    execute_process(COMMAND "${PATHDEFORM}" ${ARGN} --out "${out}" --no-figures --quiet
      RESULT_VARIABLE rc_${run} ERROR_VARIABLE err_${run} OUTPUT_QUIET TIMEOUT 600)
    if(NOT rc_${run} MATCHES "^[01]$" OR NOT EXISTS "${out}/${file}")
      message(SEND_ERROR "${name} (run ${run}): exit ${rc_${run}}, no ${file}? ${err_${run}}")
      math(EXPR n "${failures} + 1")
      set(failures ${n} PARENT_SCOPE)
      return()
    endif()
  endforeach()
  if(NOT rc_a STREQUAL rc_b)
    message(SEND_ERROR "${name}: exit codes differ (${rc_a} vs ${rc_b})")
    math(EXPR n "${failures} + 1")
    set(failures ${n} PARENT_SCOPE)
    return()
  endif()
  normalised("${WORK}/${name}_a/${file}" a)
  normalised("${WORK}/${name}_b/${file}" b)
  string(LENGTH "${a}" bytes)
  if(NOT a STREQUAL b)
    # Point at the first difference.
    set(i 0)
    string(LENGTH "${b}" bytes_b)
    while(i LESS bytes AND i LESS bytes_b)
      string(SUBSTRING "${a}" ${i} 1 ca)
      string(SUBSTRING "${b}" ${i} 1 cb)
      if(NOT ca STREQUAL cb)
        break()
      endif()
      math(EXPR i "${i} + 1")
    endwhile()
    math(EXPR from "${i} - 120")
    if(from LESS 0)
      set(from 0)
    endif()
    string(SUBSTRING "${a}" ${from} 240 around_a)
    string(SUBSTRING "${b}" ${from} 240 around_b)
    message(SEND_ERROR "${name}: ${file} differs at byte ${i}\n  a: ...${around_a}...\n"
                       "  b: ...${around_b}...")
    math(EXPR n "${failures} + 1")
    set(failures ${n} PARENT_SCOPE)
  else()
    file(SHA256 "${WORK}/${name}_a/${file}" sha)
    message(STATUS "${name}: ${file} identical over two runs (${bytes} bytes, exit ${rc_a})")
  endif()
endfunction()

check_twice(deform_trailer result.json deform "${SOURCE}/tests/data/trailer_corridor.yaml")
check_twice(deform_car result.json deform "${SOURCE}/tests/data/car.yaml")
check_twice(plan_depot result.json plan "${SOURCE}/tests/data/plan_depot.yaml")
check_twice(deform_planned result.json deform "${SOURCE}/tests/data/plan_depot.yaml")
check_twice(simulate_tiny trace.json simulate "${SOURCE}/tests/data/simulate_tiny.yaml")
check_twice(simulate_planned trace.json simulate "${SOURCE}/tests/data/plan_depot.yaml")
check_twice(demo_static result.json demo --static)
check_twice(demo trace.json demo)

if(failures GREATER 0)
  message(FATAL_ERROR "determinism: ${failures} check(s) failed")
endif()
