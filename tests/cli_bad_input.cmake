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
# An extra argument is the expected text itself (the scenario is then not read: a FIFO).
function(expect_bad_input command name scenario)
  set(expected "")
  if(ARGC GREATER 3)
    set(expected "${ARGV3}")
  elseif(EXISTS "${scenario}" AND NOT IS_DIRECTORY "${scenario}")
    file(STRINGS "${scenario}" first_line LIMIT_COUNT 1)
    if(first_line MATCHES "^# expect: (.+)$")
      set(expected "${CMAKE_MATCH_1}")
    endif()
  endif()
  set(out "${WORK}/${command}_${name}")
  if(DEFINED bad_out)  # a caller's --out
    set(out "${bad_out}")
  endif()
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

# --- issue 20: inputs that blocked, wrote before failing, or raced ---------------------------

# Not a regular file: refused at once, no blocking open (the timeout would fail the check).
set(fifo "${WORK}/fifo.yaml")
execute_process(COMMAND mkfifo "${fifo}" RESULT_VARIABLE rc)
if(NOT rc STREQUAL "0")
  message(SEND_ERROR "mkfifo ${fifo} failed (${rc})")
  math(EXPR failures "${failures} + 1")
endif()
foreach(command deform plan simulate)
  expect_bad_input(${command} fifo "${fifo}" "fifo.yaml: cannot read file (a FIFO; a scenario is a regular file)")
  expect_bad_input(${command} directory "${SOURCE}/data"
    "data: cannot read file (a directory; a scenario is a regular file)")
endforeach()

# A Latin-1 file name (its stem would be the scenario's name): exit 2 before anything is
# written, as an invalid UTF-8 `name` (tests/data/bad/invalid_utf8_name.yaml). The bytes are
# made by printf: CMake strings cannot hold them.
execute_process(
  COMMAND sh -c "printf 'robot: {model: unicycle}\\npath: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}\\n' > \"$1/caf$(printf '\\351').yaml\"; printf '%s' \"$1/caf$(printf '\\351').yaml\"" sh "${WORK}"
  OUTPUT_VARIABLE latin1 RESULT_VARIABLE rc)
foreach(command deform plan simulate)
  expect_bad_input(${command} latin1_file_name "${latin1}" "the file name is not valid UTF-8 (byte")
endforeach()
# An --out that is not UTF-8.
execute_process(
  COMMAND sh -c "printf '%s' \"$1/out$(printf '\\351')\"" sh "${WORK}" OUTPUT_VARIABLE latin1_out)
set(bad_out "${latin1_out}")
expect_bad_input(deform latin1_out "${SOURCE}/data/unicycle.yaml"
  "--out: the folder name is not valid UTF-8 (byte")
unset(bad_out)
if(EXISTS "${latin1_out}")
  message(SEND_ERROR "deform latin1_out: the folder was created")
  math(EXPR failures "${failures} + 1")
  string(APPEND failed_checks " latin1_out_created")
endif()

# A long closed loop (10^6 steps of 1 ms) for the lock and the wall-clock guard.
set(long "${WORK}/long_simulation.yaml")
file(WRITE "${long}" "robot: {model: unicycle}\npath: {start: [0, 0, 0], segments: [{inputs: \
[1, 0], length: 10}]}\nsimulation: {dt: 0.001, timeout: 1000, speed: 0.01}\n")

# The wall-clock guard: a tiny limit on the long run ends it with exit 1 and the message,
# well before the test's own timeout.
execute_process(
  COMMAND "${PATHDEFORM}" simulate "${long}" --out "${WORK}/wall_clock" --quiet
          --max-wall-time 0.5
  RESULT_VARIABLE rc OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr TIMEOUT ${timeout_short})
if(NOT rc STREQUAL "1" OR NOT stderr MATCHES "the wall-clock limit --max-wall-time 0.5 s was reached")
  message(SEND_ERROR "wall_clock: exit code ${rc} (expected 1), stderr: ${stderr}")
  math(EXPR failures "${failures} + 1")
  string(APPEND failed_checks " wall_clock")
else()
  message(STATUS "wall_clock: exit 1, ${stderr}")
endif()
# Every command has the option, before or after the subcommand; 0 and inf turn it off.
foreach(value 0 inf 1e9)
  execute_process(
    COMMAND "${PATHDEFORM}" --max-wall-time ${value} demo --static --no-figures --quiet
            --out "${WORK}/wall_clock_off"
    RESULT_VARIABLE rc TIMEOUT ${timeout_long})
  if(NOT rc STREQUAL "0")
    message(SEND_ERROR "--max-wall-time ${value}: exit code ${rc} (expected 0)")
    math(EXPR failures "${failures} + 1")
    string(APPEND failed_checks " wall_clock_${value}")
  endif()
endforeach()
foreach(value -1 abc nan)
  execute_process(COMMAND "${PATHDEFORM}" demo --max-wall-time ${value} --out "${WORK}/wall_bad"
    RESULT_VARIABLE rc ERROR_VARIABLE stderr TIMEOUT ${timeout_short})
  if(NOT rc STREQUAL "2" OR EXISTS "${WORK}/wall_bad")
    message(SEND_ERROR "--max-wall-time ${value}: exit code ${rc} (expected 2, nothing written)")
    math(EXPR failures "${failures} + 1")
    string(APPEND failed_checks " wall_clock_${value}")
  endif()
endforeach()

# Two runs on one --out: the first holds the folder's lock (an flock), the second is refused
# with exit 2 naming --out and writes nothing. The shell starts the first, waits until it
# holds the lock (flock -n fails), then runs the second; the first is then ended by its pid.
set(shared_out "${WORK}/shared_out")
execute_process(
  COMMAND sh -c "
    \"$1\" simulate \"$2\" --out \"$3\" --quiet --no-figures --max-wall-time 60 &
    first=$!
    i=0
    while flock -n \"$3/.pathdeform.lock\" true 2>/dev/null || [ ! -e \"$3/.pathdeform.lock\" ]; do
      i=$((i + 1)); [ $i -gt 600 ] && break; sleep 0.1
    done
    \"$1\" deform \"$4\" --out \"$3\" --no-figures
    echo \"second=$?\"
    kill $first; wait $first
    ls -A \"$3\"
  " sh "${PATHDEFORM}" "${long}" "${shared_out}" "${SOURCE}/data/unicycle.yaml"
  RESULT_VARIABLE rc OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr TIMEOUT ${timeout_long})
if(NOT stdout MATCHES "second=2"
   OR NOT stderr MATCHES "--out [^\n]*shared_out: another pathdeform run is writing to this folder"
   OR stdout MATCHES "result.json")
  message(SEND_ERROR "shared --out: the second run was not refused\n  stdout: ${stdout}\n  stderr: ${stderr}")
  math(EXPR failures "${failures} + 1")
  string(APPEND failed_checks " shared_out")
else()
  message(STATUS "shared --out: the second run exit 2, nothing written")
endif()
# The lock dies with its process: the folder is usable again at once.
expect_run(shared_out_after 0 "${shared_out}" result.json collision_free
  deform "${SOURCE}/data/unicycle.yaml" --no-figures)

if(failures GREATER 0)
  # Repeated last, in one line, so that a truncated log still says which checks failed.
  message(FATAL_ERROR "cli_bad_input: ${failures} check(s) failed:${failed_checks}")
endif()
