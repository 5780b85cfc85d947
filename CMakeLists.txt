cmake_minimum_required(VERSION 3.18)
project(taifun VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(TAIFUN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TAIFUN_BUILD_BENCH "Build the Google Benchmark programs" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C HL)
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)

# Provenance: every output file records the version and the commit it was built from.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE TAIFUN_GIT_COMMIT
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT TAIFUN_GIT_COMMIT)
  set(TAIFUN_GIT_COMMIT "unknown")
endif()
configure_file(cmake/version.hpp.in ${CMAKE_BINARY_DIR}/generated/taifun/version.hpp @ONLY)

# One library, one folder per physics concept (lib/<concept>/*.cpp).
file(GLOB_RECURSE TAIFUN_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/lib/*.cpp)
add_library(taifun STATIC ${TAIFUN_LIB_SOURCES})
target_include_directories(taifun PUBLIC ${CMAKE_SOURCE_DIR}/lib ${CMAKE_BINARY_DIR}/generated)
target_include_directories(taifun SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(taifun PUBLIC Eigen3::Eigen fmt::fmt Threads::Threads ${HDF5_HL_LIBRARIES} ${HDF5_C_LIBRARIES})
target_compile_definitions(taifun PUBLIC ${HDF5_DEFINITIONS})
target_compile_options(taifun PRIVATE -Wall -Wextra)

# Tools: tools/<name>/*.cpp becomes the executable <name>; main only parses options.
file(GLOB TAIFUN_TOOL_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tools/*)
foreach(dir ${TAIFUN_TOOL_DIRS})
  if(IS_DIRECTORY ${dir})
    get_filename_component(tool ${dir} NAME)
    file(GLOB tool_sources CONFIGURE_DEPENDS ${dir}/*.cpp)
    if(tool_sources)
      add_executable(${tool} ${tool_sources})
      target_link_libraries(${tool} PRIVATE taifun CLI11::CLI11)
      target_compile_options(${tool} PRIVATE -Wall -Wextra)
      install(TARGETS ${tool} RUNTIME DESTINATION bin)
    endif()
  endif()
endforeach()

if(TAIFUN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB TAIFUN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*_test.cpp)
  add_executable(taifun_tests ${TAIFUN_TEST_SOURCES})
  target_link_libraries(taifun_tests PRIVATE taifun GTest::gtest GTest::gtest_main)
  target_compile_definitions(taifun_tests PRIVATE
    TAIFUN_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    TAIFUN_BINARY_DIR="${CMAKE_BINARY_DIR}")
  include(GoogleTest)
  gtest_discover_tests(taifun_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
  # Whole-tool tests (shell scripts in tests/cli) run the built executables.
  file(GLOB TAIFUN_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/cli/*.sh)
  foreach(t ${TAIFUN_CLI_TESTS})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME cli.${name} COMMAND bash ${t} ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
    set_tests_properties(cli.${name} PROPERTIES TIMEOUT 900)
  endforeach()
endif()

if(TAIFUN_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    file(GLOB TAIFUN_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.cpp)
    foreach(src ${TAIFUN_BENCH_SOURCES})
      get_filename_component(name ${src} NAME_WE)
      add_executable(${name} ${src})
      target_link_libraries(${name} PRIVATE taifun benchmark::benchmark)
    endforeach()
  endif()
endif()
