cmake_minimum_required(VERSION 3.22)
project(pathdeform VERSION 0.1.0 LANGUAGES CXX)

option(PATHDEFORM_BUILD_TESTS "Build the test suite" ON)
option(PATHDEFORM_BUILD_CLI "Build the pathdeform command-line tool (needs yaml-cpp, nlohmann_json, CLI11, Cairo)" ON)
option(PATHDEFORM_BUILD_PYTHON "Build the Python module (needs pybind11 and Debian's python3 with numpy)" ON)
option(PATHDEFORM_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
option(PATHDEFORM_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
set(PATHDEFORM_BUILD_ROS AUTO CACHE STRING "Build the ROS 1 nodes (ros/): AUTO when ROS 1 is installed, ON, OFF")
set_property(CACHE PATHDEFORM_BUILD_ROS PROPERTY STRINGS AUTO ON OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

if(PATHDEFORM_SANITIZE)
  # Every report is fatal (-fno-sanitize-recover): a sanitized test passes only with none.
  # clang's "undefined" group leaves out float-divide-by-zero, which is IEEE behaviour the
  # core relies on (it produces inf/NaN and then tests for them).
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PATHDEFORM_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PATHDEFORM_BUILD_FUZZERS needs clang (libFuzzer): "
                        "configure with CXX=clang++-14")
  endif()
  # Coverage feedback from the libraries too, not only from the fuzz targets' own files.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

set(PATHDEFORM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

# --- core: models, paths, basis, potential, deformer (Eigen only) ------------------------
add_library(pathdeform
  src/core/types.cpp
  src/core/articulated.cpp
  src/core/model.cpp
  src/core/models.cpp
  src/core/geometry.cpp
  src/core/path.cpp
  src/core/basis.cpp
  src/core/potential.cpp
  src/core/deformer.cpp
  src/core/record.cpp)
add_library(pathdeform::pathdeform ALIAS pathdeform)
target_compile_features(pathdeform PUBLIC cxx_std_20)
target_include_directories(pathdeform PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(pathdeform PUBLIC Eigen3::Eigen)
target_compile_options(pathdeform PRIVATE ${PATHDEFORM_WARNINGS})
set_target_properties(pathdeform PROPERTIES POSITION_INDEPENDENT_CODE ON)

# --- reactive: the controller a robot calls every cycle (spec §13; Eigen only) ------------
add_library(pathdeform_reactive src/reactive/navigator.cpp src/reactive/follower.cpp
  src/reactive/free_space.cpp
  src/reactive/controller.cpp)
add_library(pathdeform::reactive ALIAS pathdeform_reactive)
target_link_libraries(pathdeform_reactive PUBLIC pathdeform)
target_compile_options(pathdeform_reactive PRIVATE ${PATHDEFORM_WARNINGS})
set_target_properties(pathdeform_reactive PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(PATHDEFORM_BUILD_CLI)
  find_package(yaml-cpp REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(CLI11 REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

  # --- maps: ROS map_server occupancy maps (YAML + PGM/PNG) -----------------------------
  find_package(PNG REQUIRED)
  add_library(pathdeform_maps src/maps/occupancy_map.cpp)
  add_library(pathdeform::maps ALIAS pathdeform_maps)
  target_link_libraries(pathdeform_maps PUBLIC pathdeform PRIVATE PNG::PNG)
  target_compile_options(pathdeform_maps PRIVATE ${PATHDEFORM_WARNINGS})
  set_target_properties(pathdeform_maps PROPERTIES POSITION_INDEPENDENT_CODE ON)

  # --- planning: initial paths with OMPL (Reeds-Shepp / Dubins) ----------------------------
  find_package(ompl REQUIRED)
  add_library(pathdeform_planning src/planning/planner.cpp src/planning/dubins.cpp
                                src/planning/steering.cpp src/planning/shortcut.cpp
                                src/planning/search.cpp src/planning/field_search.cpp)
  add_library(pathdeform::planning ALIAS pathdeform_planning)
  target_include_directories(pathdeform_planning SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(pathdeform_planning PUBLIC pathdeform PRIVATE ${OMPL_LIBRARIES})
  target_compile_options(pathdeform_planning PRIVATE ${PATHDEFORM_WARNINGS})
  set_target_properties(pathdeform_planning PROPERTIES POSITION_INDEPENDENT_CODE ON)

  # --- sim: true world, laser, localisation error, the closed loop around the controller ---
  add_library(pathdeform_sim src/sim/world.cpp src/sim/sensor.cpp src/sim/simulation.cpp)
  add_library(pathdeform::sim ALIAS pathdeform_sim)
  target_link_libraries(pathdeform_sim PUBLIC pathdeform_reactive pathdeform_check)
  target_compile_options(pathdeform_sim PRIVATE ${PATHDEFORM_WARNINGS})
  set_target_properties(pathdeform_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)

  # --- io: scenario files (YAML) and result files (JSON) ---------------------------------
  add_library(pathdeform_io src/io/files.cpp src/io/map_file.cpp src/io/scenario.cpp src/io/scenario_path.cpp src/io/yaml_reader.cpp src/io/scenario_writer.cpp src/io/demo_scenario.cpp src/io/result.cpp
    src/io/trace.cpp src/io/settings_schema.cpp)
  add_library(pathdeform::io ALIAS pathdeform_io)
  target_link_libraries(pathdeform_io PUBLIC pathdeform pathdeform_maps pathdeform_planning pathdeform_sim
    nlohmann_json::nlohmann_json PRIVATE yaml-cpp)
  target_compile_options(pathdeform_io PRIVATE ${PATHDEFORM_WARNINGS})
  set_target_properties(pathdeform_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
  # The parameter tables of docs/scenario.md and the README, generated from the settings
  # tables (ctest settings_tables_current checks them).
  add_executable(pathdeform_settings_tables src/io/settings_tables_main.cpp)
  target_link_libraries(pathdeform_settings_tables PRIVATE pathdeform_io)
  target_compile_options(pathdeform_settings_tables PRIVATE ${PATHDEFORM_WARNINGS})

  # --- render: figures with Cairo ---------------------------------------------------------
  add_library(pathdeform_render src/render/figures.cpp src/render/plot.cpp src/render/scene.cpp
    src/render/sim_figures.cpp src/render/animation.cpp src/render/bench_figures.cpp
    src/render/grid_figure.cpp)
  add_library(pathdeform::render ALIAS pathdeform_render)
  target_link_libraries(pathdeform_render PUBLIC pathdeform_io PRIVATE PkgConfig::CAIRO)
  target_compile_options(pathdeform_render PRIVATE ${PATHDEFORM_WARNINGS})
  set_target_properties(pathdeform_render PROPERTIES POSITION_INDEPENDENT_CODE ON)

  # --- app: the jobs of the CLI as functions (plan, deform, simulate) ----------------------
  add_library(pathdeform_app src/app/run.cpp)
  add_library(pathdeform::app ALIAS pathdeform_app)
  target_link_libraries(pathdeform_app PUBLIC pathdeform_io)
  target_compile_options(pathdeform_app PRIVATE ${PATHDEFORM_WARNINGS})
  set_target_properties(pathdeform_app PROPERTIES POSITION_INDEPENDENT_CODE ON)

  # --- check: the independent result checker; campaign: randomized campaigns; bench ---
  add_subdirectory(src/check)
  add_subdirectory(src/campaign)
  add_subdirectory(src/bench)

  # --- the command-line tool --------------------------------------------------------------
  add_executable(pathdeform_cli src/cli/main.cpp src/cli/output.cpp src/cli/bench_command.cpp
    src/cli/campaign_command.cpp src/cli/barn_command.cpp
    src/cli/plan_bench_command.cpp)
  set_target_properties(pathdeform_cli PROPERTIES OUTPUT_NAME pathdeform)
  target_compile_definitions(pathdeform_cli PRIVATE PATHDEFORM_VERSION="${PROJECT_VERSION}")
  target_link_libraries(pathdeform_cli PRIVATE pathdeform_app pathdeform_render pathdeform_bench
    pathdeform_campaign CLI11::CLI11)
  target_compile_options(pathdeform_cli PRIVATE ${PATHDEFORM_WARNINGS})
endif()

if(PATHDEFORM_BUILD_CLI AND PATHDEFORM_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(PATHDEFORM_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

if(PATHDEFORM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# The ROS nodes are drivers of the library, not part of it: never in the sanitized or fuzzing
# builds (ROS's own libraries are not instrumented).
if(PATHDEFORM_BUILD_CLI AND NOT PATHDEFORM_BUILD_ROS STREQUAL "OFF" AND NOT PATHDEFORM_SANITIZE
   AND NOT PATHDEFORM_BUILD_FUZZERS)
  add_subdirectory(ros)
endif()
# The C++ examples: built by default, run by ctest (examples/cpp/CMakeLists.txt).
if(PATHDEFORM_BUILD_CLI)
  add_subdirectory(examples/cpp)
endif()

# --- install: find_package(pathdeform [COMPONENTS <layer>...]) ----------------------------
# Every installed header belongs to an installed, exported library: the core's headers
# (include/pathdeform/*.hpp) go with pathdeform::pathdeform, the folder include/pathdeform/<layer>
# with pathdeform::<layer> (target pathdeform_<layer>, EXPORT_NAME <layer>, one export file
# each). bench, campaign and render are the project's own tools (the CLI's benchmarks,
# campaigns and figures): neither their libraries nor their headers are installed. check (the
# ground-truth geometry and the independent checker) is installed: sim stands on it. The config file (cmake/pathdeformConfig.cmake.in) finds each layer's
# dependencies, the private ones of these static libraries too.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(PATHDEFORM_PUBLIC_LAYERS reactive check maps planning sim io app)  # bottom-up
set(PATHDEFORM_PRIVATE_LAYERS bench campaign render)
set(PATHDEFORM_INSTALLED_LAYERS reactive)
if(PATHDEFORM_BUILD_CLI)
  list(APPEND PATHDEFORM_INSTALLED_LAYERS check maps planning sim io app)
endif()
# A new folder of headers is sorted into one list or the other before anything installs it.
file(GLOB _pathdeform_header_dirs LIST_DIRECTORIES true RELATIVE ${PROJECT_SOURCE_DIR}/include/pathdeform
  ${PROJECT_SOURCE_DIR}/include/pathdeform/*)
foreach(_dir IN LISTS _pathdeform_header_dirs)
  if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/include/pathdeform/${_dir}
     AND NOT _dir IN_LIST PATHDEFORM_PUBLIC_LAYERS AND NOT _dir IN_LIST PATHDEFORM_PRIVATE_LAYERS)
    message(FATAL_ERROR "include/pathdeform/${_dir}: add it to PATHDEFORM_PUBLIC_LAYERS (installed "
      "and exported as pathdeform::${_dir}) or to PATHDEFORM_PRIVATE_LAYERS (not installed)")
  endif()
endforeach()
set(PATHDEFORM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/pathdeform)

install(TARGETS pathdeform EXPORT pathdeformTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
file(GLOB _pathdeform_core_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/pathdeform/*.hpp)
install(FILES ${_pathdeform_core_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pathdeform)
install(EXPORT pathdeformTargets NAMESPACE pathdeform:: DESTINATION ${PATHDEFORM_CMAKE_DIR})

foreach(_layer IN LISTS PATHDEFORM_INSTALLED_LAYERS)
  set_target_properties(pathdeform_${_layer} PROPERTIES EXPORT_NAME ${_layer})
  install(TARGETS pathdeform_${_layer} EXPORT pathdeform-${_layer}Targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY include/pathdeform/${_layer} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pathdeform)
  install(EXPORT pathdeform-${_layer}Targets NAMESPACE pathdeform:: DESTINATION ${PATHDEFORM_CMAKE_DIR})
endforeach()

# OMPL's package (1.5.2 on Debian 12) gives paths in variables, not a target, and the static
# planning library would export those paths as they are. Installed, it links pathdeform::_ompl
# instead, an imported target the config file makes from find_dependency(ompl); the build tree
# keeps the paths.
if(TARGET pathdeform_planning)
  get_target_property(_type pathdeform_planning TYPE)
  if(_type STREQUAL "STATIC_LIBRARY")
    get_target_property(_links pathdeform_planning INTERFACE_LINK_LIBRARIES)
    set(_rewritten "")
    set(_seen FALSE)
    foreach(_link IN LISTS _links)
      # A private item of a static library appears as $<LINK_ONLY:name>, or bare for a path.
      foreach(_lib IN LISTS OMPL_LIBRARIES)
        if(_link STREQUAL "$<LINK_ONLY:${_lib}>" OR _link STREQUAL _lib)
          set(_link "$<LINK_ONLY:$<BUILD_INTERFACE:${_lib}>>")
          set(_seen TRUE)
        endif()
      endforeach()
      list(APPEND _rewritten "${_link}")
    endforeach()
    if(NOT _seen)
      message(FATAL_ERROR "pathdeform_planning no longer links \${OMPL_LIBRARIES} privately: "
        "update the install section (pathdeform::_ompl)")
    endif()
    list(APPEND _rewritten "$<LINK_ONLY:$<INSTALL_INTERFACE:pathdeform::_ompl>>")
    set_property(TARGET pathdeform_planning PROPERTY INTERFACE_LINK_LIBRARIES "${_rewritten}")
  endif()
endif()

configure_package_config_file(cmake/pathdeformConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/pathdeformConfig.cmake
  INSTALL_DESTINATION ${PATHDEFORM_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pathdeformConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pathdeformConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/pathdeformConfigVersion.cmake
  DESTINATION ${PATHDEFORM_CMAKE_DIR})
if(PATHDEFORM_BUILD_CLI)
  install(TARGETS pathdeform_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
