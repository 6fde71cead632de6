# pathdeform campaign on the command line: exit codes and the files it writes.
# -DPATHDEFORM=<executable> -DWORK=<scratch directory>
file(REMOVE_RECURSE ${WORK})

function(expect_exit code)
  execute_process(COMMAND ${PATHDEFORM} campaign ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out
    ERROR_VARIABLE err)
  if(NOT rc EQUAL code)
    message(FATAL_ERROR "campaign ${ARGN}: exit ${rc}, expected ${code}\n${out}\n${err}")
  endif()
  set(last_out "${out}" PARENT_SCOPE)
endfunction()

expect_exit(2 --model boat --count 3 --out ${WORK}/bad)
expect_exit(2 --count 0 --out ${WORK}/bad)
expect_exit(2 --count 3)
expect_exit(2 --count 3 --threads -1 --out ${WORK}/bad)
expect_exit(2 --count 3 --out /proc/pathdeform_cannot_be_here)

expect_exit(0 --model car --count 4 --seed 5 --closed-loop-every 2 --out ${WORK}/ok --quiet)
if(NOT EXISTS ${WORK}/ok/campaign.json)
  message(FATAL_ERROR "campaign.json not written")
endif()
if(NOT last_out MATCHES "false successes 0, invariant violations 0,")
  message(FATAL_ERROR "summary table missing:\n${last_out}")
endif()
file(READ ${WORK}/ok/campaign.json json)
string(JSON fs GET "${json}" false_successes)
string(JSON cases GET "${json}" models car cases)
if(NOT fs EQUAL 0 OR NOT cases EQUAL 4)
  message(FATAL_ERROR "campaign.json: false_successes ${fs}, cases ${cases}")
endif()
