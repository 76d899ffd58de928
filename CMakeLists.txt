cmake_minimum_required(VERSION 3.16)
project(lodlab VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(LODLAB_BUILD_TESTS "Build the GoogleTest suite" ON)
# AddressSanitizer + UndefinedBehaviorSanitizer over everything (CI's second build).
option(LODLAB_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(LODLAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer targets (clang only): scripts/fuzz.sh configures a build with this on.
option(LODLAB_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(LODLAB_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# One warning set for every target, lodlab's own and the sources it compiles from packages
# (glad's generated loader, ImGui's backends): the build must stay free of warnings.
add_library(lodlab_warnings INTERFACE)
target_compile_options(lodlab_warnings INTERFACE -Wall -Wextra)

find_package(CLI11 REQUIRED)
find_package(tinyobjloader REQUIRED) # Debian: libtinyobjloader-dev (float build, libtinyobjloader.so)
find_package(Threads REQUIRED)

# ---- core: no GL, GLFW or ImGui ---------------------------------------------------------
add_library(lodcore STATIC
  core/util/parallel.cpp
  core/io/mesh.cpp
  core/io/files.cpp
  core/io/formats.cpp
  core/io/obj.cpp
  core/io/off.cpp
  core/io/ply.cpp
  core/spatial/closest_point.cpp
  core/eval/metro.cpp
  core/simplify/measures.cpp
  core/simplify/classify.cpp
  core/simplify/adjacency.cpp
  core/simplify/checker.cpp
  core/simplify/live_mesh.cpp
  core/simplify/legality.cpp
  core/simplify/measure_terms.cpp
  core/simplify/qem.cpp
  core/simplify/engine.cpp
  core/sequence/sequence.cpp
  core/sequence/lodseq.cpp
  core/sequence/lod_select.cpp
  core/sequence/level_error.cpp
)
target_include_directories(lodcore PUBLIC core/include PRIVATE core)
target_link_libraries(lodcore PRIVATE tinyobjloader::tinyobjloader PUBLIC Threads::Threads)
# What the bench and the white-box tests see beyond the public headers: core's private modules.
add_library(lodcore_internal INTERFACE)
target_include_directories(lodcore_internal INTERFACE core)
target_link_libraries(lodcore_internal INTERFACE lodcore)
target_link_libraries(lodcore PRIVATE lodlab_warnings)

# ---- app: what lodlab, lodview and lodlab bench share (progress, JSON, paths, background builds)
add_library(lodapp STATIC app/cli_support.cpp app/build_queue.cpp app/boundary_tracker.cpp app/bench_stats.cpp)
target_include_directories(lodapp PUBLIC app)
target_link_libraries(lodapp PUBLIC lodcore PRIVATE lodcore_internal lodlab_warnings)

# ---- app: the lodlab CLI ----------------------------------------------------------------
add_executable(lodlab app/lodlab.cpp)
target_link_libraries(lodlab PRIVATE lodapp lodcore Threads::Threads)
target_link_libraries(lodlab PRIVATE CLI11::CLI11)
target_link_libraries(lodlab PRIVATE lodlab_warnings)

# ---- app: the lodview viewer (OpenGL 3.3 core, GLFW, Dear ImGui, EGL / OSMesa) ----------
option(LODLAB_BUILD_VIEWER "Build lodview" ON)
if(LODLAB_BUILD_VIEWER)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(VIEWER_DEPS REQUIRED IMPORTED_TARGET glfw3 egl osmesa imgui stb)
  find_program(GLAD_EXECUTABLE glad REQUIRED)
  # glad 2 generates the GL 3.3 core loader offline from the specs that python3-glad ships.
  set(GLAD_DIR ${CMAKE_BINARY_DIR}/glad)
  add_custom_command(
    OUTPUT ${GLAD_DIR}/src/gl.c ${GLAD_DIR}/include/glad/gl.h
    COMMAND ${GLAD_EXECUTABLE} --api gl:core=3.3 --out-path ${GLAD_DIR} --quiet --reproducible c
    COMMENT "glad: generating the OpenGL 3.3 core loader")
  add_library(glad STATIC ${GLAD_DIR}/src/gl.c)
  target_include_directories(glad PUBLIC ${GLAD_DIR}/include)
  target_link_libraries(glad PRIVATE lodlab_warnings)
  # The shaders in shaders/ are compiled into the binary.
  add_custom_command(
    OUTPUT ${CMAKE_BINARY_DIR}/generated/shader_sources.h
    COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_BINARY_DIR}/generated/shader_sources.h -DDIR=${CMAKE_SOURCE_DIR}/shaders
            -P ${CMAKE_SOURCE_DIR}/cmake/embed_shaders.cmake
    DEPENDS ${CMAKE_SOURCE_DIR}/shaders/mesh.vert ${CMAKE_SOURCE_DIR}/shaders/mesh.frag ${CMAKE_SOURCE_DIR}/cmake/embed_shaders.cmake)
  set(IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)
  add_executable(lodview app/lodview.cpp app/viewer_app.cpp app/input_queue.cpp app/renderer.cpp app/headless.cpp
                 ${IMGUI_BACKENDS}/imgui_impl_glfw.cpp ${IMGUI_BACKENDS}/imgui_impl_opengl3.cpp
                 ${CMAKE_BINARY_DIR}/generated/shader_sources.h)
  # ImGui's OpenGL 3 backend loads GL through glad too, not through its bundled imgl3w loader:
  # one loader for the program, and 1.86's imgl3w writes one pointer past its table (54 names,
  # 53 slots), which UndefinedBehaviorSanitizer stops on.
  set_source_files_properties(${IMGUI_BACKENDS}/imgui_impl_opengl3.cpp PROPERTIES
    COMPILE_DEFINITIONS IMGUI_IMPL_OPENGL_LOADER_CUSTOM
    COMPILE_OPTIONS "-include;glad/gl.h")
  target_include_directories(lodview PRIVATE app ${CMAKE_BINARY_DIR}/generated /usr/include/imgui/backends)
  target_compile_definitions(lodview PRIVATE LODLAB_DEFAULT_MESH="${CMAKE_SOURCE_DIR}/assets/cow.off")
  target_link_libraries(lodview PRIVATE lodlab_warnings lodapp lodcore glad PkgConfig::VIEWER_DEPS CLI11::CLI11 Threads::Threads ${CMAKE_DL_LIBS})
endif()

# ---- benchmark (lodlab bench): meshoptimizer and Google Benchmark are linked here only ----
option(LODLAB_BUILD_BENCH "Build lodlab_bench (needs libmeshoptimizer-dev, libbenchmark-dev)" ON)
if(LODLAB_BUILD_BENCH)
  find_package(meshoptimizer QUIET)
  find_package(benchmark QUIET)
  if(meshoptimizer_FOUND AND benchmark_FOUND)
    add_executable(lodlab_bench app/bench.cpp)
    target_include_directories(lodlab_bench PRIVATE app)
    target_link_libraries(lodlab_bench PRIVATE lodlab_warnings lodapp lodcore_internal meshoptimizer::meshoptimizer benchmark::benchmark CLI11::CLI11)
    target_compile_definitions(lodlab_bench PRIVATE LODLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                               LODLAB_BINARY_DIR="${CMAKE_BINARY_DIR}")
  else()
    message(STATUS "lodlab bench not built: libmeshoptimizer-dev or libbenchmark-dev missing")
  endif()
endif()

# ---- tests ------------------------------------------------------------------------------
if(LODLAB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  # Core tests: the library alone, no executable (issue 11 §1).
  add_executable(lodlab_core_tests
    tests/test_io.cpp
    tests/test_classify.cpp
    tests/test_measures.cpp
    tests/test_simplify.cpp
    tests/test_engine_parts.cpp
    tests/test_sequence.cpp
    tests/test_lod_select.cpp
    tests/test_level_error.cpp
    tests/test_metro.cpp
    tests/test_quality_reference.cpp
  )
  target_link_libraries(lodlab_core_tests PRIVATE lodlab_warnings lodcore_internal GTest::gtest GTest::gtest_main)
  target_compile_definitions(lodlab_core_tests PRIVATE
    LODLAB_ASSETS="${CMAKE_SOURCE_DIR}/assets"
    LODLAB_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data")
  # CLI and viewer tests: lodlab, lodview and lodlab bench end to end.
  add_executable(lodlab_cli_tests
    tests/test_cli.cpp
    tests/test_robustness.cpp
    tests/test_build_queue.cpp
    tests/test_boundary_tracker.cpp
    tests/test_bench_stats.cpp
  )
  target_link_libraries(lodlab_cli_tests PRIVATE lodlab_warnings lodapp lodcore_internal GTest::gtest GTest::gtest_main)
  target_compile_definitions(lodlab_cli_tests PRIVATE
    LODLAB_ASSETS="${CMAKE_SOURCE_DIR}/assets"
    LODLAB_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data"
    LODLAB_BINARY="$<TARGET_FILE:lodlab>")
  add_dependencies(lodlab_cli_tests lodlab)
  if(TARGET lodlab_bench)
    target_compile_definitions(lodlab_cli_tests PRIVATE LODLAB_HAVE_BENCH=1)
    add_dependencies(lodlab_cli_tests lodlab_bench)
  endif()
  if(LODLAB_BUILD_VIEWER)
    target_sources(lodlab_cli_tests PRIVATE tests/test_viewer.cpp)
    target_compile_definitions(lodlab_cli_tests PRIVATE LODVIEW_BINARY="$<TARGET_FILE:lodview>")
    add_dependencies(lodlab_cli_tests lodview)
  endif()
  # the dependency check of scripts/check-deps.sh, on a fixture that reproduces issue 9's bug
  add_test(NAME CheckDeps.CatchesUndeclaredPackages COMMAND bash ${CMAKE_SOURCE_DIR}/tests/deps/test_check_deps.sh)
  set_tests_properties(CheckDeps.CatchesUndeclaredPackages PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  include(GoogleTest)
  gtest_discover_tests(lodlab_core_tests DISCOVERY_TIMEOUT 60)
  gtest_discover_tests(lodlab_cli_tests DISCOVERY_TIMEOUT 60)
endif()

# ---- fuzz targets -------------------------------------------------------------------------
if(LODLAB_FUZZ)
  foreach(format obj off ply)
    add_executable(fuzz_${format} tests/fuzz/fuzz_mesh.cpp)
    target_compile_definitions(fuzz_${format} PRIVATE LODLAB_FUZZ_FORMAT="${format}")
    target_link_libraries(fuzz_${format} PRIVATE lodlab_warnings lodcore_internal -fsanitize=fuzzer)
  endforeach()
  add_executable(fuzz_lodseq tests/fuzz/fuzz_lodseq.cpp)
  target_link_libraries(fuzz_lodseq PRIVATE lodlab_warnings lodcore_internal -fsanitize=fuzzer)
endif()
