# The command line end to end (ctest test cli_bad_input):
#   cmake -DPATHDEFORM=<exe> -DWORK=<scratch dir> -DSOURCE=<tests dir> [-DSANITIZED=ON]
#         -P cli_bad_input.cmake
# Every tests/data/bad/*.yaml must exit 2 with an error on stderr and write nothing, for
# deform, plan and simulate; a missing file too; a start inside an obstacle must exit 1 and
# write result.json with status endpoint_in_collision. plan on a good fixture exits 0 with
# status planned; a start in an occupied map cell exits 1 with start_invalid; simulate on a
# tiny fixture writes trace.json; demo --static writes result.json.

foreach(var PATHDEFORM WORK SOURCE)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "cli_bad_input.cmake: -D${var}=... is required")
  endif()
endforeach()

# Under ASan + UBSan (the sanitized_suite build) every run is 5 to 10 times slower and the
# large scan needs 3 GB: the time limits are five times longer and the scan has 10^5 points
# instead of 10^6 (the release suite keeps the million).
if(SANITIZED)
  set(slow 5)
  set(blocks 99)
else()
  set(slow 1)
  set(blocks 999)
endif()
math(EXPR timeout_short "60 * ${slow}")
math(EXPR timeout_long "120 * ${slow}")
set(failed_checks "")

file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(failures 0)

# Runs `pathdeform <command> <scenario>`; checks the exit code, that stderr has an error line
# (containing the fixture's "# expect: <text>" first line, when it has one: the field and the
# reason) and that nothing (no result.json, no trace.json) was written.
function(expect_bad_input command name scenario)
  set(expected "")
  if(EXISTS "${scenario}")
    file(STRINGS "${scenario}" first_line LIMIT_COUNT 1)
    if(first_line MATCHES "^# expect: (.+)$")
      set(expected "${CMAKE_MATCH_1}")
    endif()
  endif()
  set(out "${WORK}/${command}_${name}")
  execute_process(
    COMMAND "${PATHDEFORM}" ${command} "${scenario}" --out "${out}" --no-figures
    RESULT_VARIABLE rc OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr TIMEOUT ${timeout_short})
  set(problems "")
  if(NOT rc STREQUAL "2")
    string(APPEND problems " exit code ${rc} (expected 2);")
  endif()
  if(NOT stderr MATCHES "pathdeform: error: [^\n]+")
    string(APPEND problems " no 'pathdeform: error:' line on stderr;")
  elseif(NOT expected STREQUAL "")
    string(FIND "${stderr}" "${expected}" at)
    if(at EQUAL -1)
      string(APPEND problems " stderr does not name '${expected}';")
    endif()
  endif()
  foreach(output result.json trace.json)
    if(EXISTS "${out}/${output}")
      string(APPEND problems " ${output} was written;")
    endif()
  endforeach()
  if(problems)
    message(SEND_ERROR "${command} ${name}:${problems}\n  stdout: ${stdout}\n  stderr: ${stderr}")
    math(EXPR n "${failures} + 1")
    set(failures ${n} PARENT_SCOPE)
    set(failed_checks "${failed_checks} ${command}_${name}:${problems}" PARENT_SCOPE)
  else()
    string(STRIP "${stderr}" stderr)
    message(STATUS "${command} ${name}: exit 2, ${stderr}")
  endif()
endfunction()

# Runs `pathdeform <args>` expecting exit code `code` and `file` written in `out` with a
# "status" of `status`.
function(expect_run name code out file status)
  execute_process(
    COMMAND "${PATHDEFORM}" ${ARGN} --out "${out}"
    RESULT_VARIABLE rc OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr TIMEOUT ${timeout_long})
  set(problems "")
  if(NOT rc MATCHES "^(${code})$")
    string(APPEND problems " exit code ${rc} (expected ${code});")
  endif()
  if(NOT EXISTS "${out}/${file}")
    string(APPEND problems " no ${file};")
  else()
    file(READ "${out}/${file}" document)
    string(JSON actual ERROR_VARIABLE json_error GET "${document}" status)
    if(json_error OR NOT actual MATCHES "^(${status})$")
      string(APPEND problems " status '${actual}' ${json_error} (expected ${status});")
    endif()
  endif()
  if(problems)
    message(SEND_ERROR "${name}:${problems}\n  stdout: ${stdout}\n  stderr: ${stderr}")
    math(EXPR n "${failures} + 1")
    set(failures ${n} PARENT_SCOPE)
    set(failed_checks "${failed_checks} ${name}:${problems}" PARENT_SCOPE)
  else()
    string(STRIP "${stdout}" stdout)
    message(STATUS "${name}: exit ${rc}, ${stdout}")
  endif()
endfunction()

file(GLOB bad_files "${SOURCE}/data/bad/*.yaml")
list(LENGTH bad_files bad_count)
if(bad_count LESS 12)
  message(SEND_ERROR "expected at least 12 files in ${SOURCE}/data/bad (found ${bad_count})")
  math(EXPR failures "${failures} + 1")
endif()
foreach(file IN LISTS bad_files)
  get_filename_component(name "${file}" NAME_WE)
  foreach(command deform plan simulate)
    expect_bad_input(${command} "${name}" "${file}")
  endforeach()
endforeach()

foreach(command deform plan simulate)
  expect_bad_input(${command} missing_file "${WORK}/no_such_scenario.yaml")
endforeach()
# plan needs a goal: a scenario without one is bad input for plan (and fine for deform).
expect_bad_input(plan no_goal "${SOURCE}/data/unicycle.yaml")

# A bad command line is bad input as well.
execute_process(COMMAND "${PATHDEFORM}" deform --no-such-flag
  RESULT_VARIABLE rc ERROR_VARIABLE stderr OUTPUT_QUIET TIMEOUT ${timeout_short})
if(NOT rc STREQUAL "2" OR NOT stderr MATCHES "error")
  message(SEND_ERROR "bad command line: exit code ${rc} (expected 2), stderr: ${stderr}")
  math(EXPR failures "${failures} + 1")
endif()

# The start configuration collides: the run itself reports it, exit 1, result.json written.
set(out "${WORK}/endpoint_collision")
execute_process(
  COMMAND "${PATHDEFORM}" deform "${SOURCE}/data/endpoint_collision.yaml" --out "${out}"
          --no-figures
  RESULT_VARIABLE rc OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr TIMEOUT ${timeout_long})
if(NOT rc STREQUAL "1")
  message(SEND_ERROR "endpoint_collision: exit code ${rc} (expected 1)\n  stderr: ${stderr}")
  math(EXPR failures "${failures} + 1")
elseif(NOT EXISTS "${out}/result.json")
  message(SEND_ERROR "endpoint_collision: no result.json")
  math(EXPR failures "${failures} + 1")
else()
  file(READ "${out}/result.json" result)
  string(JSON status ERROR_VARIABLE json_error GET "${result}" status)
  if(json_error OR NOT status STREQUAL "endpoint_in_collision")
    message(SEND_ERROR "endpoint_collision: status '${status}' ${json_error} "
                       "(expected endpoint_in_collision)")
    math(EXPR failures "${failures} + 1")
  else()
    message(STATUS "endpoint_collision: exit 1, status ${status}")
  endif()
endif()

# plan: a good fixture on a real map (with the figures), and a start in an occupied cell.
expect_run(plan_depot 0 "${WORK}/plan_depot" result.json planned
  plan "${SOURCE}/data/plan_depot.yaml")
if(NOT EXISTS "${WORK}/plan_depot/workspace.png")
  message(SEND_ERROR "plan_depot: no workspace.png")
  math(EXPR failures "${failures} + 1")
endif()
expect_run(plan_start_occupied 1 "${WORK}/plan_start_occupied" result.json start_invalid
  plan "${SOURCE}/data/plan_start_occupied.yaml" --no-figures)
# deform and simulate plan first; a failed plan is a status of the run (exit 1).
expect_run(deform_planned 0 "${WORK}/deform_planned" result.json collision_free
  deform "${SOURCE}/data/plan_depot.yaml" --no-figures)
expect_run(simulate_start_occupied 1 "${WORK}/simulate_start_occupied" trace.json start_invalid
  simulate "${SOURCE}/data/plan_start_occupied.yaml" --no-figures)
# simulate: a tiny closed loop writes trace.json (its outcome is test_sim.cpp's business).
expect_run(simulate_tiny "0|1" "${WORK}/simulate_tiny" trace.json
  "goal_reached|stopped_blocked|timeout|collision" simulate "${SOURCE}/data/simulate_tiny.yaml"
  --quiet)
# demo --static: the offline deformation of the demo corridor.
expect_run(demo_static 0 "${WORK}/demo_static" result.json collision_free demo --static
  --no-figures)

# --- the rest of the bad-input list (tests/robustness/data): none crashes, hangs, or claims
# success it did not earn.
set(robust "${SOURCE}/robustness/data")
# A start inside an obstacle, with a goal: every command ends start_invalid (exit 1).
expect_run(plan_start_in_obstacle 1 "${WORK}/plan_start_in_obstacle" result.json start_invalid
  plan "${robust}/start_in_obstacle_goal.yaml" --no-figures)
expect_run(deform_start_in_obstacle 1 "${WORK}/deform_start_in_obstacle" result.json
  start_invalid deform "${robust}/start_in_obstacle_goal.yaml" --no-figures)
expect_run(simulate_start_in_obstacle_goal 1 "${WORK}/simulate_start_in_obstacle_goal" trace.json
  start_invalid simulate "${robust}/start_in_obstacle_goal.yaml" --no-figures)
# A given path starting inside an obstacle, closed loop: any status but goal_reached.
expect_run(simulate_start_in_obstacle 1 "${WORK}/simulate_start_in_obstacle" trace.json
  "collision|stopped_blocked|timeout|start_invalid|endpoint_in_collision"
  simulate "${robust}/start_in_obstacle_simulate.yaml" --no-figures --quiet)
# An empty scan: nothing to avoid.
expect_run(deform_empty_scan 0 "${WORK}/deform_empty_scan" result.json collision_free
  deform "${robust}/empty_scan.yaml" --no-figures)
expect_run(simulate_empty_scan 0 "${WORK}/simulate_empty_scan" trace.json goal_reached
  simulate "${robust}/empty_scan.yaml" --no-figures --quiet)
# A path that does not move: a status, never a crash.
expect_run(deform_zero_motion "0|1" "${WORK}/deform_zero_motion" result.json
  "collision_free|max_iterations|stalled|rank_deficient|numerical_failure|endpoint_in_collision"
  deform "${robust}/zero_motion.yaml" --no-figures)

# A scan of 10^6 points (10^5 sanitized), generated here (26 MB; not committed): 1000 blocks
# (100) of 1000 points on the band 5 <= y < 6, x in [0, 1000), far from the path along y = 0.
# deform handles it; simulate refuses it with a limit message (each point is a square of the simulated world).
set(block "")
foreach(j RANGE 999)
  math(EXPR fx "(${j} * 7919) % 1000")
  string(LENGTH "${fx}" digits)
  string(SUBSTRING "000" ${digits} -1 pad)
  string(LENGTH "${j}" digits)
  string(SUBSTRING "000" ${digits} -1 pad_j)
  if(j GREATER 0)
    string(APPEND block ", ")
  endif()
  string(APPEND block "[@.${pad_j}${j}, 5.${pad}${fx}]")
endforeach()
set(million "${WORK}/million_points.yaml")
# The first line is what simulate must say; deform reads it as a comment.
math(EXPR point_count "(${blocks} + 1) * 1000")
file(WRITE "${million}" "# expect: obstacles.points: too many for simulate (got ${point_count}, at most \
20000\nrobot: {model: unicycle}\npath: {start: [0, 0, 0], segments: [{inputs: [1, 0], \
length: 6}], step: 0.1}\ndeformation: {max_iterations: 5}\nobstacles:\n  points: [")
foreach(i RANGE ${blocks})
  string(REPLACE "@" "${i}" chunk "${block}")
  if(i GREATER 0)
    file(APPEND "${million}" ", ")
  endif()
  file(APPEND "${million}" "${chunk}")
endforeach()
file(APPEND "${million}" "]\n")
string(TIMESTAMP t0 "%s")
expect_run(deform_million_points 0 "${WORK}/deform_million_points" result.json collision_free
  deform "${million}" --no-figures)
string(TIMESTAMP t1 "%s")
math(EXPR seconds "${t1} - ${t0}")
message(STATUS "deform_million_points took ${seconds} s")
expect_bad_input(simulate million_points "${million}")

if(failures GREATER 0)
  # Repeated last, in one line, so that a truncated log still says which checks failed.
  message(FATAL_ERROR "cli_bad_input: ${failures} check(s) failed:${failed_checks}")
endif()
