# Randomized campaigns: scenario generation, parallel runs, statistics, failing cases.
find_package(Threads REQUIRED)
add_library(pathdeform_campaign campaign.cpp generator.cpp barn.cpp planning_bench.cpp)
add_library(pathdeform::campaign ALIAS pathdeform_campaign)
target_link_libraries(pathdeform_campaign PUBLIC pathdeform_app pathdeform_check PRIVATE Threads::Threads)
target_compile_options(pathdeform_campaign PRIVATE ${PATHDEFORM_WARNINGS})
set_target_properties(pathdeform_campaign PROPERTIES POSITION_INDEPENDENT_CODE ON)
