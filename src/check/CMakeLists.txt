# The ground-truth geometry (Boost.Geometry, header-only: a build-time dependency only) and the
# independent checker, which shares no code with the potential or the deformer.
find_package(Boost 1.74 REQUIRED)
add_library(pathdeform_check checker.cpp geometry.cpp)
add_library(pathdeform::check ALIAS pathdeform_check)
target_link_libraries(pathdeform_check PUBLIC pathdeform PRIVATE $<BUILD_INTERFACE:Boost::headers>)
target_compile_options(pathdeform_check PRIVATE ${PATHDEFORM_WARNINGS})
set_target_properties(pathdeform_check PROPERTIES POSITION_INDEPENDENT_CODE ON)
