cmake_minimum_required(VERSION 3.16)
project(lodlab VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(LODLAB_BUILD_TESTS "Build the GoogleTest suite" ON)

find_package(tinyobjloader REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# ---- core: no GL, GLFW or ImGui ---------------------------------------------------------
add_library(lodcore STATIC
  core/io.cpp
  core/mesh.cpp
  core/measures.cpp
  core/simplify.cpp
  core/sequence.cpp
)
target_include_directories(lodcore PUBLIC core)
target_link_libraries(lodcore PUBLIC tinyobjloader::tinyobjloader)
target_compile_options(lodcore PRIVATE -Wall -Wextra)

# ---- app: the lodlab CLI ----------------------------------------------------------------
add_executable(lodlab app/lodlab.cpp app/cli_support.cpp)
target_link_libraries(lodlab PRIVATE lodcore Threads::Threads)
target_link_libraries(lodlab PRIVATE CLI11::CLI11)
target_compile_options(lodlab PRIVATE -Wall -Wextra)

# ---- tests ------------------------------------------------------------------------------
if(LODLAB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_executable(lodlab_tests
    tests/test_io.cpp
    tests/test_classify.cpp
    tests/test_measures.cpp
    tests/test_simplify.cpp
    tests/test_sequence.cpp
  )
  target_link_libraries(lodlab_tests PRIVATE lodcore GTest::gtest GTest::gtest_main)
  target_compile_definitions(lodlab_tests PRIVATE
    LODLAB_ASSETS="${CMAKE_SOURCE_DIR}/assets"
    LODLAB_BINARY="$<TARGET_FILE:lodlab>")
  add_dependencies(lodlab_tests lodlab)
  include(GoogleTest)
  gtest_discover_tests(lodlab_tests DISCOVERY_TIMEOUT 60)
endif()
