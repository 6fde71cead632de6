# The independent checker: shares no code with the potential or the deformer.
add_library(pathdeform_check checker.cpp geometry.cpp)
add_library(pathdeform::check ALIAS pathdeform_check)
target_link_libraries(pathdeform_check PUBLIC pathdeform)
target_compile_options(pathdeform_check PRIVATE ${PATHDEFORM_WARNINGS})
set_target_properties(pathdeform_check PROPERTIES POSITION_INDEPENDENT_CODE ON)
