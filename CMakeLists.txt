cmake_minimum_required(VERSION 3.16)
project(lodlab VERSION 0.2.0 LANGUAGES C CXX)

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
# (glad's generated loader, ImGui's backends): the build must stay free of warnings, and CI
# builds with LODLAB_WERROR=ON.
option(LODLAB_WERROR "Treat warnings as errors" OFF)
add_library(lodlab_warnings INTERFACE)
# (Clang's -Wconversion also turns on -Wsign-conversion, which GCC's does not in C++: off, so that
# both compilers check the same.)
target_compile_options(lodlab_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       $<$<CXX_COMPILER_ID:Clang>:-Wno-sign-conversion> $<$<BOOL:${LODLAB_WERROR}>:-Werror>)
# The sources compiled from packages (glad's loader, ImGui's backends) get all but -Wconversion,
# which ImGui 1.86's backends trip (int to float in their mouse and viewport code).
add_library(lodlab_package_warnings INTERFACE)
target_compile_options(lodlab_package_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<BOOL:${LODLAB_WERROR}>:-Werror>)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(CLI11 REQUIRED)
find_package(tinyobjloader REQUIRED) # Debian: libtinyobjloader-dev (float build, libtinyobjloader.so)
find_package(TinyGLTF REQUIRED) # Debian: libtinygltf-dev (the glTF reader; libtinygltf.so)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED) # every JSON the programs write, and the tests read (nlohmann-json3-dev)

# ---- core: no GL, GLFW or ImGui ---------------------------------------------------------
set(LODLAB_CORE_SOURCES
  core/util/parallel.cpp
  core/util/worker_pool.cpp
  core/io/mesh.cpp
  core/io/files.cpp
  core/io/gltf.cpp
  core/io/gltf_animation.cpp
  core/io/gltf_scene.cpp
  core/io/formats.cpp
  core/io/obj.cpp
  core/io/off.cpp
  core/io/ply.cpp
  core/spatial/closest_point.cpp
  core/eval/metro.cpp
  core/eval/deviation.cpp
  core/eval/normal_map.cpp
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
# The version header, generated into the build tree and installed with the public headers.
configure_file(core/include/lodlab/version.h.in ${CMAKE_BINARY_DIR}/generated/include/lodlab/version.h @ONLY)
# Compiled once (position-independent), linked twice: lodlab::core (static, what lodlab and
# lodview link) and lodlab::core_shared, both liblodlab.
add_library(lodcore_objects OBJECT ${LODLAB_CORE_SOURCES})
set_target_properties(lodcore_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(lodcore_objects PUBLIC core/include ${CMAKE_BINARY_DIR}/generated/include PRIVATE core)
target_link_libraries(lodcore_objects PRIVATE lodlab_warnings)
target_link_libraries(lodcore_objects PRIVATE tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json
                      Threads::Threads)
add_library(lodcore STATIC $<TARGET_OBJECTS:lodcore_objects>)
add_library(lodcore_shared SHARED $<TARGET_OBJECTS:lodcore_objects>)
foreach(lib lodcore lodcore_shared)
  target_include_directories(${lib} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/core/include> $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${lib} PRIVATE tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF PUBLIC Threads::Threads)
  target_compile_features(${lib} PUBLIC cxx_std_17)
endforeach()
set_target_properties(lodcore PROPERTIES OUTPUT_NAME lodlab EXPORT_NAME core)
set_target_properties(lodcore_shared PROPERTIES OUTPUT_NAME lodlab EXPORT_NAME core_shared
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
add_library(lodlab::core ALIAS lodcore)
add_library(lodlab::core_shared ALIAS lodcore_shared)
# What the bench and the white-box tests see beyond the public headers: core's private modules.
add_library(lodcore_internal INTERFACE)
target_include_directories(lodcore_internal INTERFACE core)
target_link_libraries(lodcore_internal INTERFACE lodcore)

# ---- app: what lodlab, lodview and lodlab bench share (progress, JSON, paths, background builds)
add_library(lodapp STATIC app/cli_support.cpp app/build_queue.cpp app/boundary_tracker.cpp app/bench/bench_stats.cpp)
target_include_directories(lodapp PUBLIC app)
target_link_libraries(lodapp PUBLIC lodcore CLI11::CLI11 nlohmann_json::nlohmann_json PRIVATE lodcore_internal lodlab_warnings)

# ---- app: the lodlab CLI ----------------------------------------------------------------
add_executable(lodlab app/lodlab/main.cpp app/lodlab/common.cpp app/lodlab/simplify.cpp app/lodlab/build.cpp
               app/lodlab/extract.cpp app/lodlab/export.cpp app/lodlab/info.cpp app/lodlab/metro.cpp
               app/lodlab/menu.cpp app/lodlab/bake.cpp)
target_link_libraries(lodlab PRIVATE lodapp lodcore Threads::Threads)
# stb_image_write for lodlab bake-normals' PNGs (Debian's libstb-dev builds the implementation)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LODLAB_STB REQUIRED IMPORTED_TARGET stb)
target_link_libraries(lodlab PRIVATE PkgConfig::LODLAB_STB)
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
  target_link_libraries(glad PRIVATE lodlab_package_warnings)
  # The shaders in shaders/ are compiled into the binary.
  add_custom_command(
    OUTPUT ${CMAKE_BINARY_DIR}/generated/shader_sources.h
    COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_BINARY_DIR}/generated/shader_sources.h -DDIR=${CMAKE_SOURCE_DIR}/shaders
            -P ${CMAKE_SOURCE_DIR}/cmake/embed_shaders.cmake
    DEPENDS ${CMAKE_SOURCE_DIR}/shaders/mesh.vert ${CMAKE_SOURCE_DIR}/shaders/mesh.frag ${CMAKE_SOURCE_DIR}/cmake/embed_shaders.cmake)
  # Dear ImGui's GLFW and OpenGL 3 backends: Debian's libimgui-dev ships them as sources only.
  set(IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)
  foreach(backend imgui_impl_glfw.cpp imgui_impl_opengl3.cpp)
    if(NOT EXISTS ${IMGUI_BACKENDS}/${backend})
      message(FATAL_ERROR "lodview: ${IMGUI_BACKENDS}/${backend} is missing; install libimgui-dev (bash scripts/bootstrap.sh does), or configure with -DLODLAB_BUILD_VIEWER=OFF")
    endif()
  endforeach()
  add_library(imgui_backends STATIC ${IMGUI_BACKENDS}/imgui_impl_glfw.cpp ${IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
  target_include_directories(imgui_backends PUBLIC /usr/include/imgui/backends)
  # ImGui's OpenGL 3 backend loads GL through glad too, not through its bundled imgl3w loader:
  # one loader for the program, and 1.86's imgl3w writes one pointer past its table (54 names,
  # 53 slots), which UndefinedBehaviorSanitizer stops on.
  target_compile_definitions(imgui_backends PRIVATE IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
  set_source_files_properties(${IMGUI_BACKENDS}/imgui_impl_opengl3.cpp PROPERTIES COMPILE_OPTIONS "-include;glad/gl.h")
  target_link_libraries(imgui_backends PUBLIC PkgConfig::VIEWER_DEPS PRIVATE glad lodlab_package_warnings)
  add_executable(lodview
    app/lodview/main.cpp       # the command line
    app/lodview/options.cpp    # option values
    app/lodview/scene.cpp      # the base mesh and its sequences
    app/lodview/image.cpp      # images, labels, PNG
    app/lodview/gl_context.cpp # headless OpenGL: EGL, OSMesa
    app/lodview/renderer.cpp   # shaders, GPU meshes, cameras
    app/lodview/capture.cpp    # headless single capture and the Fig. 14 grid
    app/lodview/field.cpp      # the field scene and automatic LOD
    app/lodview/input_queue.cpp
    app/lodview/viewer.cpp     # the window's state
    app/lodview/panels.cpp     # the window's panels
    app/lodview/window.cpp     # the window's loop
    ${CMAKE_BINARY_DIR}/generated/shader_sources.h)
  target_include_directories(lodview PRIVATE app ${CMAKE_BINARY_DIR}/generated)
  target_link_libraries(lodview PRIVATE lodlab_warnings lodapp lodcore glad imgui_backends PkgConfig::VIEWER_DEPS CLI11::CLI11 Threads::Threads ${CMAKE_DL_LIBS})
endif()

# ---- benchmark (lodlab bench): meshoptimizer and Google Benchmark are linked here only ----
set(LODLAB_NPM_DIR "${CMAKE_BINARY_DIR}/npm" CACHE PATH
    "Where scripts/bootstrap.sh installs the npm packages the glTF tests and the bench run (docs/development.md)")
option(LODLAB_BUILD_BENCH "Build lodlab_bench (needs libmeshoptimizer-dev, libbenchmark-dev)" ON)
if(LODLAB_BUILD_BENCH)
  find_package(meshoptimizer QUIET)
  find_package(benchmark QUIET)
  if(meshoptimizer_FOUND AND benchmark_FOUND)
    add_executable(lodlab_bench app/bench/bench.cpp)
    target_include_directories(lodlab_bench PRIVATE app)
    target_link_libraries(lodlab_bench PRIVATE lodlab_warnings lodapp lodcore_internal meshoptimizer::meshoptimizer benchmark::benchmark CLI11::CLI11)
    target_compile_definitions(lodlab_bench PRIVATE LODLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}" LODLAB_NPM_DIR="${LODLAB_NPM_DIR}"
                               LODLAB_BINARY_DIR="${CMAKE_BINARY_DIR}")
  else()
    message(STATUS "lodlab bench not built: libmeshoptimizer-dev or libbenchmark-dev missing")
  endif()
endif()

# ---- data and install ---------------------------------------------------------------------
# The build tree holds share/lodlab/ as an installed prefix does, so the programs find the
# bundled assets relative to themselves in both (no source path is compiled in).
set(LODLAB_ASSETS cow.off spider.obj spider.mtl SpiderTex.jpg wal67ar_small.jpg wal69ar_small.jpg drkwood2.jpg
    engineflare1.jpg bunny_holes.ply stanford_bunny.obj SOURCES.md)
foreach(asset ${LODLAB_ASSETS})
  configure_file(assets/${asset} ${CMAKE_BINARY_DIR}/share/lodlab/assets/${asset} COPYONLY)
endforeach()
install(TARGETS lodlab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET lodview)
  install(TARGETS lodview RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(TARGETS lodcore lodcore_shared EXPORT lodlabTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY core/include/lodlab DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES ${CMAKE_BINARY_DIR}/generated/include/lodlab/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lodlab)
list(TRANSFORM LODLAB_ASSETS PREPEND assets/ OUTPUT_VARIABLE LODLAB_ASSET_FILES)
install(FILES ${LODLAB_ASSET_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/lodlab/assets)
install(DIRECTORY shaders/ DESTINATION ${CMAKE_INSTALL_DATADIR}/lodlab/shaders)
install(FILES LICENSE README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/lodlab)
set(LODLAB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/lodlab)
install(EXPORT lodlabTargets NAMESPACE lodlab:: DESTINATION ${LODLAB_CMAKE_DIR})
configure_package_config_file(cmake/lodlabConfig.cmake.in ${CMAKE_BINARY_DIR}/lodlabConfig.cmake
                              INSTALL_DESTINATION ${LODLAB_CMAKE_DIR})
# 0.x: a minor version may change the API, so only the same major.minor is compatible.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/lodlabConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/lodlabConfig.cmake ${CMAKE_BINARY_DIR}/lodlabConfigVersion.cmake
        DESTINATION ${LODLAB_CMAKE_DIR})

# ---- tests ------------------------------------------------------------------------------
if(LODLAB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  # Core tests: the library alone, no executable.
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
    tests/test_attributes.cpp
    tests/test_animation.cpp
    tests/test_normal_map.cpp
  )
  target_link_libraries(lodlab_core_tests PRIVATE lodlab_warnings lodcore_internal nlohmann_json::nlohmann_json
                        GTest::gtest GTest::gtest_main)
  target_compile_definitions(lodlab_core_tests PRIVATE
    LODLAB_ASSETS="${CMAKE_SOURCE_DIR}/assets"
    LODLAB_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data")
  # CLI and viewer tests: lodlab, lodview and lodlab bench end to end.
  add_executable(lodlab_cli_tests
    tests/test_cli.cpp
    tests/test_export.cpp
    tests/test_scene.cpp
    tests/test_robustness.cpp
    tests/test_build_queue.cpp
    tests/test_boundary_tracker.cpp
    tests/test_bench_stats.cpp
  )
  target_link_libraries(lodlab_cli_tests PRIVATE lodlab_warnings lodapp lodcore_internal nlohmann_json::nlohmann_json
                        GTest::gtest GTest::gtest_main)
  target_compile_definitions(lodlab_cli_tests PRIVATE
    LODLAB_ASSETS="${CMAKE_SOURCE_DIR}/assets"
    LODLAB_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data"
    LODLAB_BINARY="$<TARGET_FILE:lodlab>"
    LODLAB_SCRIPTS="${CMAKE_SOURCE_DIR}/scripts"
    LODLAB_NPM_DIR="${LODLAB_NPM_DIR}")
  add_dependencies(lodlab_cli_tests lodlab)
  if(TARGET lodlab_bench)
    target_compile_definitions(lodlab_cli_tests PRIVATE LODLAB_HAVE_BENCH=1)
    add_dependencies(lodlab_cli_tests lodlab_bench)
  endif()
  if(LODLAB_BUILD_VIEWER)
    target_sources(lodlab_cli_tests PRIVATE tests/test_capture.cpp tests/test_window.cpp tests/viewer_test_util.cpp)
    target_compile_definitions(lodlab_cli_tests PRIVATE LODVIEW_BINARY="$<TARGET_FILE:lodview>")
    add_dependencies(lodlab_cli_tests lodview)
  endif()
  # Labels: core (the library alone), cli (lodlab end to end, the build checks), viewer (lodview,
  # headless and in a window), each _fast or _slow (over about 3 s each). ctest -L takes a
  # regular expression: `ctest -L fast` is core and cli without the slow ones, the
  # edit-compile-test loop; `ctest -L core`, `-L slow` and so on select as their names say.
  # (One label a test: gtest_discover_tests cannot pass a list of labels through.)
  set(LODLAB_SLOW_CORE_TESTS
    Simplify.EveryMethodOnEveryAssetWithInvariantChecks Batched.EveryMethodKeepsTheInvariantsAndReachesAsFarAsExact
    Batched.QemAndTheFoldTestsToo QualityReference.MetroMeanWithinOnePercentOfTheStoredReading
    Simplify.FoldBudgetKeepsEveryLevelNearItsBudgetAndChangesNothingBefore
    Simplify.FoldPenaltyOnlyReordersAndRecordsTheMeasuresOwnCost Metro.DeterministicForAFixedSeed
    LevelError.ReadingsAgreeWithADenseMetroRun Legality.FoldEstimatesSharedAmongThreadsGiveTheSameSequence)
  set(LODLAB_SLOW_CLI_TESTS BenchCli.* Interrupt.CtrlCLeavesNoPartialFile MetroCli.JsonKeysAndErrors
    Cli.FoldBudgetReachesTheEngineAndMetroReadsIt Export.RealClientsReadTheChains SceneClients.*)
  list(JOIN LODLAB_SLOW_CORE_TESTS ":" slow_core)
  list(JOIN LODLAB_SLOW_CLI_TESTS ":" slow_cli)
  include(GoogleTest)
  gtest_discover_tests(lodlab_core_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-${slow_core}" PROPERTIES LABELS core_fast)
  gtest_discover_tests(lodlab_core_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${slow_core}" PROPERTIES LABELS core_slow)
  gtest_discover_tests(lodlab_cli_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-${slow_cli}:Viewer.*:Window.*"
                       PROPERTIES LABELS cli_fast)
  gtest_discover_tests(lodlab_cli_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${slow_cli}" PROPERTIES LABELS cli_slow)
  if(LODLAB_BUILD_VIEWER)
    gtest_discover_tests(lodlab_cli_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "Viewer.*:Window.*"
                         PROPERTIES LABELS viewer_slow)
  endif()
  # The dependency check of scripts/check-deps.sh, on a fixture with an undeclared package.
  add_test(NAME CheckDeps.CatchesUndeclaredPackages COMMAND bash ${CMAKE_SOURCE_DIR}/tests/deps/test_check_deps.sh)
  set_tests_properties(CheckDeps.CatchesUndeclaredPackages PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS cli_slow)
  # The include graph: no module cycle, no back edge between core's stages.
  add_test(NAME CheckIncludes.NoCycleNoBackEdge COMMAND python3 ${CMAKE_SOURCE_DIR}/scripts/check-includes.py ${CMAKE_SOURCE_DIR})
  add_test(NAME CheckIncludes.CatchesEachDefect COMMAND bash ${CMAKE_SOURCE_DIR}/tests/includes/test_check_includes.sh)
  set_tests_properties(CheckIncludes.NoCycleNoBackEdge CheckIncludes.CatchesEachDefect PROPERTIES LABELS cli_fast)
  # cmake --install, then a project outside the tree finds and links the library. Not under the
  # sanitizers: the installed library would need the consumer built with them too.
  if(NOT LODLAB_SANITIZE AND NOT LODLAB_FUZZ)
    add_test(NAME Install.ConsumerFindsLinksAndRuns COMMAND bash ${CMAKE_SOURCE_DIR}/tests/consumer/run.sh
             ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
    set_tests_properties(Install.ConsumerFindsLinksAndRuns PROPERTIES LABELS cli_slow TIMEOUT 300)
  endif()
endif()

# ---- fuzz targets -------------------------------------------------------------------------
if(LODLAB_FUZZ)
  foreach(format obj off ply gltf glb)
    add_executable(fuzz_${format} tests/fuzz/fuzz_mesh.cpp)
    target_compile_definitions(fuzz_${format} PRIVATE LODLAB_FUZZ_FORMAT="${format}")
    target_link_libraries(fuzz_${format} PRIVATE lodlab_warnings lodcore_internal -fsanitize=fuzzer)
  endforeach()
  add_executable(fuzz_scene tests/fuzz/fuzz_scene.cpp)
  target_link_libraries(fuzz_scene PRIVATE lodlab_warnings lodcore_internal -fsanitize=fuzzer)
  add_executable(fuzz_lodseq tests/fuzz/fuzz_lodseq.cpp)
  target_link_libraries(fuzz_lodseq PRIVATE lodlab_warnings lodcore_internal -fsanitize=fuzzer)
endif()
