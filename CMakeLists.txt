cmake_minimum_required(VERSION 3.18)
project(taifun VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Release flags are CMake's own default, "-O3 -DNDEBUG" with GCC and Clang (the benchmark
# figures of docs/ are measured so), kept in the cache variable CMAKE_CXX_FLAGS_RELEASE that
# -DCMAKE_CXX_FLAGS_RELEASE=... overrides; they are no longer forced here.
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT CMAKE_CXX_FLAGS_RELEASE MATCHES "-O3")
  message(STATUS "CMAKE_CXX_FLAGS_RELEASE = '${CMAKE_CXX_FLAGS_RELEASE}' (not -O3): benchmark "
                 "figures will differ from docs/")
endif()

option(TAIFUN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TAIFUN_BUILD_BENCH "Build the Google Benchmark programs" ON)
# Checked builds (scripts/test.sh --sanitize, scripts/fuzz.sh; README "Fuzzing and sanitizers").
option(TAIFUN_SANITIZE "Instrument everything with AddressSanitizer + UBSan" OFF)
option(TAIFUN_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang only)" OFF)
option(TAIFUN_WERROR "Compiler warnings are errors (scripts/test.sh with CI=true)" OFF)

# Warnings of every TAIFUN target (library, tools, tests, benches, fuzz harnesses); the headers
# of Eigen, HDF5, CLI11, fmt, GoogleTest and benchmark are SYSTEM includes (imported targets),
# so only TAIFUN's own code counts. -Wno-sign-conversion: sizes are std::size_t and Eigen's
# indices are signed (Eigen::Index); every container access would need a cast, which hides the
# narrowing conversions that -Wconversion is there to catch.
set(TAIFUN_WARNINGS -Wall -Wextra -Wshadow -Wconversion -Wno-sign-conversion)
if(TAIFUN_WERROR)
  list(APPEND TAIFUN_WARNINGS -Werror)
endif()

if(TAIFUN_SANITIZE OR TAIFUN_FUZZ)
  # UBSan findings abort (a test that passes with a report printed would be no check).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # Eigen picks its allocator by __SANITIZE_ADDRESS__ (Memory.h: plain malloc when not under
  # ASan, its offset "handmade" aligned malloc under it). lib/core/linalg_*.cpp are compiled
  # uninstrumented (below), so without one choice for all files a matrix allocated there and
  # freed in an instrumented file is a bad free. The handmade allocator everywhere.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=0)
endif()
if(TAIFUN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TAIFUN_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage instrumentation everywhere; libFuzzer's main is linked into the harnesses only.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C HL)
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt REQUIRED)
# JSON documents (--json summaries, JSON attributes) are written by nlohmann-json (Debian
# nlohmann-json3-dev, header only), never by hand.
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)

# Provenance: every output file records the version and the commit it was built from. The
# version is configured once (taifun/version.hpp); the commit is looked up at BUILD time by
# cmake/git_commit.cmake, which rewrites generated/git_commit.cpp only when the hash changed, so
# a rebuild after a commit records the new hash and recompiles one file.
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/generated/taifun/version.hpp @ONLY)
set(TAIFUN_GIT_COMMIT_CPP ${PROJECT_BINARY_DIR}/generated/git_commit.cpp)
add_custom_target(taifun_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${TAIFUN_GIT_COMMIT_CPP}
          -P ${PROJECT_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${TAIFUN_GIT_COMMIT_CPP}
  COMMENT "Looking up the git commit"
  VERBATIM)
# The first configure writes it too, so that the file exists before the first build.
execute_process(COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -DOUTPUT=${TAIFUN_GIT_COMMIT_CPP} -P ${PROJECT_SOURCE_DIR}/cmake/git_commit.cmake)

# The library: one static library per folder lib/<name> (target taifun_<name>), each linking
# the folders it uses. The layers, bottom up (cmake/layering.cmake checks the graph):
include(cmake/layering.cmake)
taifun_layer(core       DEPS)
taifun_layer(modes      DEPS core)
taifun_layer(structure  DEPS modes core)
taifun_layer(aero       DEPS structure modes core)
taifun_layer(analysis   DEPS core)
taifun_layer(atmosphere DEPS core)
taifun_layer(h5         DEPS core)
taifun_layer(integrate  DEPS aero structure core)
taifun_layer(input      DEPS integrate analysis atmosphere aero structure modes core)
taifun_layer(trajectory DEPS atmosphere input core)
taifun_layer(stability  DEPS aero structure input core)
taifun_layer(io         DEPS h5 stability analysis input aero modes core)
taifun_layer(surface    DEPS io h5 input modes core)
taifun_layer(cache      DEPS io h5 stability aero core)
taifun_layer(run        DEPS cache surface io h5 stability trajectory integrate analysis input aero structure core)
taifun_layer(study      DEPS run integrate io h5 analysis input core)
taifun_layer(jobs       DEPS study run cache surface io h5 stability trajectory integrate analysis input aero modes core)
taifun_layers_done()

target_sources(taifun_core PRIVATE ${TAIFUN_GIT_COMMIT_CPP})
if(TAIFUN_SANITIZE OR TAIFUN_FUZZ)
  # Eigen's decompositions (lib/core/linalg.hpp) uninstrumented: under ASan + UBSan their
  # templates took minutes per file, the largest part of the checked build, and they are
  # Eigen's code, not TAIFUN's; what the callers do with the results stays instrumented.
  set_source_files_properties(${PROJECT_SOURCE_DIR}/lib/core/linalg_svd.cpp
    ${PROJECT_SOURCE_DIR}/lib/core/linalg_eigen.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=all")
endif()
add_dependencies(taifun_core taifun_git_commit)
target_include_directories(taifun_core PUBLIC ${PROJECT_SOURCE_DIR}/lib
                                              ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(taifun_core PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json Threads::Threads)
# HDF5 is an implementation detail of h5, the generic HDF5 layer (only lib/h5/hdf5.cpp includes
# hdf5.h; no h5 header shows an HDF5 type): PRIVATE, so no other folder can use it.
target_include_directories(taifun_h5 SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(taifun_h5 PRIVATE ${HDF5_DEFINITIONS})
target_link_libraries(taifun_h5 PRIVATE ${HDF5_HL_LIBRARIES} ${HDF5_C_LIBRARIES})

# What the tools, tests, benches and fuzz harnesses link: every folder.
add_library(taifun INTERFACE)
target_link_libraries(taifun INTERFACE ${TAIFUN_LAYERS})

# Tools: tools/<name>/*.cpp becomes the executable <name>; main only parses options.
file(GLOB TAIFUN_TOOL_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tools/*)
foreach(dir ${TAIFUN_TOOL_DIRS})
  if(IS_DIRECTORY ${dir})
    get_filename_component(tool ${dir} NAME)
    file(GLOB tool_sources CONFIGURE_DEPENDS ${dir}/*.cpp)
    if(tool_sources)
      add_executable(${tool} ${tool_sources})
      target_link_libraries(${tool} PRIVATE taifun CLI11::CLI11)
      target_compile_options(${tool} PRIVATE ${TAIFUN_WARNINGS})
      install(TARGETS ${tool} RUNTIME DESTINATION bin)
    endif()
  endif()
endforeach()

if(TAIFUN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  # Two GoogleTest programs, so that CTest can label them: taifun_tests (label unit: every
  # tests/*_test.cpp, seconds in all) and taifun_validation_tests (label validation: the files
  # below, the physics validations that march potential flow for minutes).
  file(GLOB TAIFUN_TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/*_test.cpp)
  set(TAIFUN_VALIDATION_TEST_SOURCES
    ${PROJECT_SOURCE_DIR}/tests/potential_marching_test.cpp
    ${PROJECT_SOURCE_DIR}/tests/potential_trajectory_test.cpp
    ${PROJECT_SOURCE_DIR}/tests/potential_convolution_validation_test.cpp
    ${PROJECT_SOURCE_DIR}/tests/study_examples_test.cpp
    ${PROJECT_SOURCE_DIR}/tests/auto_step_validation_test.cpp
    ${PROJECT_SOURCE_DIR}/tests/stability_property_validation_test.cpp
    ${PROJECT_SOURCE_DIR}/tests/structure_laminate_validation_test.cpp)
  list(REMOVE_ITEM TAIFUN_TEST_SOURCES ${TAIFUN_VALIDATION_TEST_SOURCES})
  include(GoogleTest)
  foreach(suite unit validation)
    if(suite STREQUAL "unit")
      set(target taifun_tests)
      set(sources ${TAIFUN_TEST_SOURCES})
    else()
      set(target taifun_validation_tests)
      set(sources ${TAIFUN_VALIDATION_TEST_SOURCES})
    endif()
    add_executable(${target} ${sources})
    target_link_libraries(${target} PRIVATE taifun GTest::gtest GTest::gtest_main)
    target_compile_options(${target} PRIVATE ${TAIFUN_WARNINGS})
    # GoogleTest and Eigen parsed once per program, not in each of its ~60 files: about half
    # of the tests' compile time, which is the largest part of CI's two builds. Not CLI11: in
    # the header it made every test file ~2 s slower (its code is compiled, not just parsed),
    # and precompiled for the tools it saved nothing measurable.
    # With a precompiled header GCC 12 no longer keeps libstdc++'s own false -Warray-bounds and
    # -Wstringop-overflow (std::string's inlined memcpy) inside the system headers: off in the
    # tests (the library's own code keeps every warning).
    target_precompile_headers(${target} PRIVATE <gtest/gtest.h> <Eigen/Dense> <complex>
      <string> <vector>)
    target_compile_options(${target} PRIVATE -Wno-array-bounds -Wno-stringop-overflow)
    target_compile_definitions(${target} PRIVATE
      TAIFUN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      TAIFUN_BINARY_DIR="${PROJECT_BINARY_DIR}")
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS ${suite})
  endforeach()
  # Whole-tool tests (shell scripts in tests/cli) run the built executables. A script that
  # declares groups (top-level lines `if group NAME; then`, tests/cli/lib.sh) gives one CTest
  # per group, cli.<script>.<group>, each rerunnable alone; its set-up block (`if setup; then`)
  # becomes the fixture cli.<script>.setup that those groups require. A script without groups
  # is one CTest, cli.<script>. The scripts are configure dependencies: a group added to one
  # re-runs the configuration, which registers it.
  file(GLOB TAIFUN_CLI_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/cli/*.sh)
  list(REMOVE_ITEM TAIFUN_CLI_TESTS ${PROJECT_SOURCE_DIR}/tests/cli/lib.sh)
  foreach(t ${TAIFUN_CLI_TESTS})
    get_filename_component(name ${t} NAME_WE)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${t})
    file(STRINGS ${t} blocks REGEX "^if (group [A-Za-z0-9_-]+|setup); then$")
    set(groups "")
    set(has_setup OFF)
    foreach(line ${blocks})
      if(line MATCHES "^if group ([A-Za-z0-9_-]+); then$")
        set(g ${CMAKE_MATCH_1})
        if(g STREQUAL "setup" OR g IN_LIST groups)
          message(FATAL_ERROR "${t}: group '${g}' declared twice or named 'setup'")
        endif()
        list(APPEND groups ${g})
      else()
        set(has_setup ON)
      endif()
    endforeach()
    if(NOT groups)
      if(has_setup)
        message(FATAL_ERROR "${t}: a set-up block (if setup; then) without any group")
      endif()
      add_test(NAME cli.${name} COMMAND bash ${t} ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
      set_tests_properties(cli.${name} PROPERTIES TIMEOUT 900 LABELS cli)
      continue()
    endif()
    if(has_setup)
      add_test(NAME cli.${name}.setup
        COMMAND bash ${t} ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} setup)
      set_tests_properties(cli.${name}.setup PROPERTIES TIMEOUT 900 LABELS cli
        FIXTURES_SETUP cli.${name})
    endif()
    foreach(g ${groups})
      add_test(NAME cli.${name}.${g} COMMAND bash ${t} ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${g})
      set_tests_properties(cli.${name}.${g} PROPERTIES TIMEOUT 900 LABELS cli)
      if(has_setup)
        set_tests_properties(cli.${name}.${g} PROPERTIES FIXTURES_REQUIRED cli.${name})
      endif()
    endforeach()
  endforeach()
  # The Slurm test starts and stops its own single-node cluster (tests/slurm/cluster.sh; ~1 min).
  if(TEST cli.workflow_slurm)
    set_tests_properties(cli.workflow_slurm PROPERTIES TIMEOUT 300)
  endif()
  # The laminate's limit-cycle onset against its boundary marches potential flow five times
  # (~6 s of CPU): a physics validation.
  if(TEST cli.laminate_lco_onset)
    set_tests_properties(cli.laminate_lco_onset PROPERTIES LABELS "cli;validation")
  endif()
endif()

# Fuzz harnesses (tests/fuzz/fuzz_<name>.cpp): with TAIFUN_FUZZ the libFuzzer programs
# fuzz_<name>; in every test build the same entry point with a plain main as fuzz_<name>_replay,
# which replays the committed regression inputs and the seed corpus (CTest fuzz.replay.<name>).
file(GLOB TAIFUN_FUZZ_HARNESSES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/fuzz/fuzz_*.cpp)
foreach(src ${TAIFUN_FUZZ_HARNESSES})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" harness ${name})
  if(TAIFUN_FUZZ)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE taifun)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    target_compile_options(${name} PRIVATE ${TAIFUN_WARNINGS})
  endif()
  if(TAIFUN_BUILD_TESTS)
    add_executable(${name}_replay ${src} ${PROJECT_SOURCE_DIR}/tests/fuzz/replay_main.cpp)
    target_link_libraries(${name}_replay PRIVATE taifun)
    target_compile_options(${name}_replay PRIVATE ${TAIFUN_WARNINGS})
    add_test(NAME fuzz.replay.${harness} COMMAND ${name}_replay
      ${PROJECT_SOURCE_DIR}/tests/fuzz/regressions/${harness} ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/${harness})
    set_tests_properties(fuzz.replay.${harness} PROPERTIES LABELS unit TIMEOUT 300)
  endif()
endforeach()

if(TAIFUN_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    file(GLOB TAIFUN_BENCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*.cpp)
    foreach(src ${TAIFUN_BENCH_SOURCES})
      get_filename_component(name ${src} NAME_WE)
      add_executable(${name} ${src})
      target_link_libraries(${name} PRIVATE taifun benchmark::benchmark)
      target_compile_options(${name} PRIVATE ${TAIFUN_WARNINGS})
      # Benchmarks of shipped example cases (stability_bench) find them here.
      target_compile_definitions(${name} PRIVATE TAIFUN_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    endforeach()
  endif()
endif()
