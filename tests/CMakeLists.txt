find_package(GTest REQUIRED)

# Under the sanitizers (SHEARBOX_ASAN) the engine runs several times slower, so the time limits
# grow; and the tests that load OpenGL, Qt and D-Bus do not count those libraries' own leaks
# (libOSMesa, libdbus and Mesa's driver keep a few hundred bytes until exit), while address and
# undefined-behaviour checks stay on there too.
set(SHEARBOX_TIMEOUT_FACTOR 1)
if(SHEARBOX_ASAN)
  set(SHEARBOX_TIMEOUT_FACTOR 8)
endif()

file(GLOB SHEARBOX_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(shearbox_tests ${SHEARBOX_TEST_SOURCES})
target_link_libraries(shearbox_tests PRIVATE shearbox_core GTest::gtest_main)
target_compile_options(shearbox_tests PRIVATE ${SHEARBOX_WARNINGS})
target_compile_definitions(shearbox_tests PRIVATE
  SHEARBOX_BINARY="$<TARGET_FILE:shearbox>"
  SHEARBOX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(shearbox_tests shearbox)
include(GoogleTest)
math(EXPR SHEARBOX_CORE_TEST_TIMEOUT "900 * ${SHEARBOX_TIMEOUT_FACTOR}")
gtest_discover_tests(shearbox_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${SHEARBOX_CORE_TEST_TIMEOUT})

# The signature cache's key follows the simulation's sources, not the diagnosis' own.
add_test(NAME EngineDigest.SimulationDigestIgnoresTheGapSources
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/simulation_digest_test.sh ${PROJECT_SOURCE_DIR})

# The vector kernels' objects share no inline function with the rest (engine/sweep_lanes.hpp).
add_test(NAME SweepAvx2.ItsObjectDefinesNoWeakSymbol
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_avx2_object_test.sh
                 ${CMAKE_BINARY_DIR}/core/CMakeFiles/shearbox_core.dir/engine/sweep_avx2.cpp.o
                 shearbox::sweep_avx2::sum_own_pairs)
add_test(NAME SweepAvx512.ItsObjectDefinesNoWeakSymbol
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_avx2_object_test.sh
                 ${CMAKE_BINARY_DIR}/core/CMakeFiles/shearbox_core.dir/engine/sweep_avx512.cpp.o
                 shearbox::sweep_avx512::sum_own_pairs)

# The layout benchmark's kernels do the same arithmetic in both layouts (bench/layout).
add_test(NAME LayoutBench.BothLayoutsGiveTheSameSums COMMAND shearbox_layout_bench --check --particles 2000)
add_test(NAME LayoutBench.NativeBuildGivesTheSameSums COMMAND shearbox_layout_bench_native --check --particles 2000)

# Figure export, ParaView export and scene tests (VTK, real `shearbox figure` processes).
if(SHEARBOX_BUILD_UI AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/figure/CMakeLists.txt)
  add_subdirectory(figure)
endif()
# Desktop app tests (QTest, a real window under xvfb-run).
if(SHEARBOX_BUILD_UI AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gui/CMakeLists.txt)
  add_subdirectory(gui)
endif()
