# A program outside lodlab's tree that uses the installed library, as a user's project would:
#   cmake -S tests/consumer -B b -DCMAKE_PREFIX_PATH=PREFIX [-DLODLAB_CONSUMER_SHARED=ON]
cmake_minimum_required(VERSION 3.16)
project(lodlab_consumer LANGUAGES CXX)
option(LODLAB_CONSUMER_SHARED "Link lodlab::core_shared instead of lodlab::core" OFF)
find_package(lodlab 0.2 REQUIRED)
add_executable(simplify_cow main.cpp)
if(LODLAB_CONSUMER_SHARED)
  target_link_libraries(simplify_cow PRIVATE lodlab::core_shared)
else()
  target_link_libraries(simplify_cow PRIVATE lodlab::core)
endif()
