# Benchmarks as a program (pathdeform bench): deformation, the replanning baseline, peak.
add_library(pathdeform_bench bench.cpp)
add_library(pathdeform::bench ALIAS pathdeform_bench)
target_link_libraries(pathdeform_bench PUBLIC pathdeform_app pathdeform_render)
target_compile_options(pathdeform_bench PRIVATE ${PATHDEFORM_WARNINGS})
# The reference scenarios live in the source tree's examples/ (overridable with --examples).
target_compile_definitions(pathdeform_bench PRIVATE
  PATHDEFORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PATHDEFORM_BUILD_TYPE="$<IF:$<BOOL:$<CONFIG>>,$<CONFIG>,none>")
set_target_properties(pathdeform_bench PROPERTIES POSITION_INDEPENDENT_CODE ON)
