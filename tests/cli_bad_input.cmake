# The command line on bad input, end to end (ctest test cli_bad_input):
#   cmake -DPATHDEFORM=<exe> -DWORK=<scratch dir> -DSOURCE=<tests dir> -P cli_bad_input.cmake
# Every tests/data/bad/*.yaml must exit 2 with an error on stderr and write no result.json;
# a missing file too; a start inside an obstacle must exit 1 and write result.json with status
# endpoint_in_collision.

foreach(var PATHDEFORM WORK SOURCE)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "cli_bad_input.cmake: -D${var}=... is required")
  endif()
endforeach()

file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(failures 0)

# Runs the CLI on `scenario`; checks the exit code and that stderr has an error line and
# that no result.json was written.
function(expect_bad_input name scenario)
  set(out "${WORK}/${name}")
  execute_process(
    COMMAND "${PATHDEFORM}" deform "${scenario}" --out "${out}" --no-figures
    RESULT_VARIABLE rc OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr TIMEOUT 60)
  set(problems "")
  if(NOT rc STREQUAL "2")
    string(APPEND problems " exit code ${rc} (expected 2);")
  endif()
  if(NOT stderr MATCHES "pathdeform: error: [^\n]+")
    string(APPEND problems " no 'pathdeform: error:' line on stderr;")
  endif()
  if(EXISTS "${out}/result.json")
    string(APPEND problems " result.json was written;")
  endif()
  if(problems)
    message(SEND_ERROR "${name}:${problems}\n  stdout: ${stdout}\n  stderr: ${stderr}")
    math(EXPR n "${failures} + 1")
    set(failures ${n} PARENT_SCOPE)
  else()
    string(STRIP "${stderr}" stderr)
    message(STATUS "${name}: exit 2, ${stderr}")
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
  expect_bad_input("${name}" "${file}")
endforeach()

expect_bad_input(missing_file "${WORK}/no_such_scenario.yaml")

# A bad command line is bad input as well.
execute_process(COMMAND "${PATHDEFORM}" deform --no-such-flag
  RESULT_VARIABLE rc ERROR_VARIABLE stderr OUTPUT_QUIET TIMEOUT 60)
if(NOT rc STREQUAL "2" OR NOT stderr MATCHES "error")
  message(SEND_ERROR "bad command line: exit code ${rc} (expected 2), stderr: ${stderr}")
  math(EXPR failures "${failures} + 1")
endif()

# The start configuration collides: the run itself reports it, exit 1, result.json written.
set(out "${WORK}/endpoint_collision")
execute_process(
  COMMAND "${PATHDEFORM}" deform "${SOURCE}/data/endpoint_collision.yaml" --out "${out}"
          --no-figures
  RESULT_VARIABLE rc OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr TIMEOUT 120)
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

if(failures GREATER 0)
  message(FATAL_ERROR "cli_bad_input: ${failures} check(s) failed")
endif()
