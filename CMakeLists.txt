cmake_minimum_required(VERSION 3.22)
project(emvlio VERSION 0.1.0 LANGUAGES C CXX)

# Release unless the user chose otherwise: the estimator is unusable at -O0.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(EMVLIO_BUILD_TESTS "Build the tests" ON)
option(EMVLIO_SANITIZE_THREAD "Build with ThreadSanitizer" OFF)

include(cmake/Warnings.cmake)
include(cmake/Dependencies.cmake)

if(EMVLIO_SANITIZE_THREAD)
  add_compile_options(-fsanitize=thread -g)
  add_link_options(-fsanitize=thread)
endif()

if(EMVLIO_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()

add_subdirectory(estimator)
add_subdirectory(render)
add_subdirectory(sim)
add_subdirectory(runner)
add_subdirectory(server)
add_subdirectory(tools)
if(EMVLIO_BUILD_TESTS)
  add_subdirectory(tests)
endif()
