# Desktop app tests (QTest). Each test function is its own ctest test, run under Xvfb: the VTK
# widgets need a real GLX context (Qt's offscreen platform has none on this stack).
add_executable(shearbox_gui_tests test_gui.cpp)
set_target_properties(shearbox_gui_tests PROPERTIES AUTOMOC ON)
target_link_libraries(shearbox_gui_tests PRIVATE shearbox_gui Qt5::Test)
target_compile_options(shearbox_gui_tests PRIVATE ${SHEARBOX_WARNINGS})
target_compile_definitions(shearbox_gui_tests PRIVATE
  SHEARBOX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SHEARBOX_GUI_BINARY="$<TARGET_FILE:shearbox-gui>"
  SHEARBOX_GUI_SCREENSHOT_DIR="${CMAKE_CURRENT_BINARY_DIR}/screenshots")
add_dependencies(shearbox_gui_tests shearbox-gui)
vtk_module_autoinit(TARGETS shearbox_gui_tests MODULES ${VTK_LIBRARIES})

find_program(XVFB_RUN xvfb-run)
foreach(test_function
    controllerPauseStepResumeStop controllerResetAndRestartAtAnyMoment
    controllerRunsToCompletionAndReplays windowContinuesARunFromItsCheckpoint
    formRefusesInvalidParameter formShowsAndTakesTheUnitsPeopleThinkIn windowShowsLiveRun
    draggingTheViewDrawsChainsAsLinesAndCylindersWhenItStops lessonRunsItsCasesOneAfterAnotherAndShowsEach windowShowsAGapDiagnosis
    executableRefusesADamagedFileWithoutTheLibrarysNoiseAtExit executableRunsDemoAndTakesScreenshot)
  if(XVFB_RUN)
    add_test(NAME gui.${test_function}
      COMMAND ${XVFB_RUN} -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:shearbox_gui_tests> ${test_function})
  else()
    add_test(NAME gui.${test_function} COMMAND $<TARGET_FILE:shearbox_gui_tests> ${test_function})
  endif()
  math(EXPR gui_timeout "120 * ${SHEARBOX_TIMEOUT_FACTOR}")
  set_tests_properties(gui.${test_function} PROPERTIES TIMEOUT ${gui_timeout} LABELS gui)
  if(SHEARBOX_ASAN) # Qt's, D-Bus's and Mesa's own leaks are not ours; the waits stretch too
    set_tests_properties(gui.${test_function} PROPERTIES ENVIRONMENT
                         "ASAN_OPTIONS=detect_leaks=0;SHEARBOX_TEST_TIME_FACTOR=${SHEARBOX_TIMEOUT_FACTOR}")
  endif()
endforeach()

# `shearbox gui ...` execs shearbox-gui from beside itself: without a display the app itself
# answers (with its own message), which proves the hand-over.
add_test(NAME gui.cliLaunchesTheApp
  COMMAND env -u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM $<TARGET_FILE:shearbox> gui
          ${PROJECT_SOURCE_DIR}/resources/configs/demo.toml --run)
set_tests_properties(gui.cliLaunchesTheApp PROPERTIES LABELS gui TIMEOUT 30
  PASS_REGULAR_EXPRESSION "shearbox-gui needs a display")
