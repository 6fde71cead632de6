# Installs the build tree into a scratch prefix, then configures, builds and runs the consumer
# (every installed header, every exported target, the controller for a few cycles), and
# configures it once more asking only for the controller, which must need only Eigen.
# -DLAYERS=a,b,...: the layers the build installs; -DCXX, -DLAUNCHER: the build's compiler.
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BINARY} --prefix ${WORK}/prefix
  RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed (${rc})")
endif()
string(REPLACE "," ";" layers "${LAYERS}")
set(compiler -DCMAKE_CXX_COMPILER=${CXX})
if(LAUNCHER)
  list(APPEND compiler -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()

execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE}/tests/consumer -B ${WORK}/build
  -DCMAKE_PREFIX_PATH=${WORK}/prefix -DCMAKE_BUILD_TYPE=Release ${compiler}
  "-DPATHDEFORM_CONSUMER_LAYERS=${layers}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the consumer failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK}/build -j2 RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the consumer failed (${rc})")
endif()
execute_process(COMMAND ${WORK}/build/consumer RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message(STATUS "consumer:\n${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the consumer failed (${rc})")
endif()

# find_package(pathdeform COMPONENTS reactive): the core and the controller, nothing else
# loaded (so none of the other layers' dependencies is needed). Configured only.
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE}/tests/consumer -B ${WORK}/build_reactive
  -DCMAKE_PREFIX_PATH=${WORK}/prefix ${compiler} -DPATHDEFORM_CONSUMER_COMPONENTS=reactive
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the consumer with COMPONENTS reactive failed (${rc})")
endif()
