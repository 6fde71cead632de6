# Randomized campaigns: scenario generation, parallel runs, statistics, failing cases.
add_library(pathdeform_campaign campaign.cpp)
add_library(pathdeform::campaign ALIAS pathdeform_campaign)
target_link_libraries(pathdeform_campaign PUBLIC pathdeform_app pathdeform_check)
target_compile_options(pathdeform_campaign PRIVATE ${PATHDEFORM_WARNINGS})
set_target_properties(pathdeform_campaign PROPERTIES POSITION_INDEPENDENT_CODE ON)
