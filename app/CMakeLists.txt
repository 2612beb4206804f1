# The command-line program: thin subcommands over shearbox_core (and, with the UI, the headless
# figure export and a launcher for the desktop app).
add_executable(shearbox main.cpp run_command.cpp info_command.cpp bench_command.cpp
  params_command.cpp study_command.cpp study_progress_line.cpp gap_command.cpp terminal_progress.cpp
  error_exit_code.cpp folder_lock.cpp)
target_link_libraries(shearbox PRIVATE shearbox_core CLI11::CLI11)
# MPI (OpenMPI from Debian) lets `mpirun -np N shearbox study` share a study's cases over ranks.
if(MPI_CXX_FOUND)
  target_link_libraries(shearbox PRIVATE MPI::MPI_CXX)
  target_compile_definitions(shearbox PRIVATE SHEARBOX_HAVE_MPI)
endif()
target_compile_options(shearbox PRIVATE ${SHEARBOX_WARNINGS})
if(SHEARBOX_BUILD_UI)
  target_sources(shearbox PRIVATE figure_command.cpp export_command.cpp report_command.cpp gui_command.cpp
    osmesa_gl_hooks.cpp)
  # OSMesa first: VTK's direct GL calls must bind to it, not to libGL (black images otherwise).
  target_link_libraries(shearbox PRIVATE PkgConfig::OSMESA shearbox_figure ${CMAKE_DL_LIBS})
  target_compile_definitions(shearbox PRIVATE SHEARBOX_HAVE_UI)
  # The GL hooks must be visible to the shared libraries that look them up.
  set_target_properties(shearbox PROPERTIES ENABLE_EXPORTS ON)
  vtk_module_autoinit(TARGETS shearbox MODULES ${VTK_LIBRARIES})
endif()

# The desktop app (Qt 5 + VTK through GLX; no OSMesa hooks here). Built beside `shearbox`, which
# execs it for `shearbox gui`.
if(SHEARBOX_BUILD_UI)
  add_executable(shearbox-gui gui_main.cpp)
  target_link_libraries(shearbox-gui PRIVATE shearbox_gui)
  target_compile_options(shearbox-gui PRIVATE ${SHEARBOX_WARNINGS})
  vtk_module_autoinit(TARGETS shearbox-gui MODULES ${VTK_LIBRARIES})
endif()
