# Figure export and ParaView export, through real `shearbox figure` / `shearbox export` processes
# with DISPLAY unset; images are compared with the baselines in baselines/.
file(GLOB SHEARBOX_FIGURE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(shearbox_figure_tests ${SHEARBOX_FIGURE_TEST_SOURCES})
target_include_directories(shearbox_figure_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(shearbox_figure_tests PRIVATE shearbox_core ${VTK_LIBRARIES} GTest::gtest_main)
target_compile_options(shearbox_figure_tests PRIVATE ${SHEARBOX_WARNINGS})
target_compile_definitions(shearbox_figure_tests PRIVATE
  SHEARBOX_BINARY="$<TARGET_FILE:shearbox>"
  SHEARBOX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SHEARBOX_FIGURE_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
vtk_module_autoinit(TARGETS shearbox_figure_tests MODULES ${VTK_LIBRARIES})
add_dependencies(shearbox_figure_tests shearbox)
math(EXPR SHEARBOX_FIGURE_TEST_TIMEOUT "300 * ${SHEARBOX_TIMEOUT_FACTOR}")
set(figure_test_properties TIMEOUT ${SHEARBOX_FIGURE_TEST_TIMEOUT})
if(SHEARBOX_ASAN) # OSMesa's own leaks are not ours (tests/CMakeLists.txt)
  list(APPEND figure_test_properties ENVIRONMENT ASAN_OPTIONS=detect_leaks=0)
endif()
gtest_discover_tests(shearbox_figure_tests DISCOVERY_TIMEOUT 60 PROPERTIES ${figure_test_properties})
