# A tiny program built against the installed package: find_package(pathdeform) must work.
cmake_minimum_required(VERSION 3.22)
project(pathdeform_consumer LANGUAGES CXX)
find_package(pathdeform REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE pathdeform::pathdeform)
