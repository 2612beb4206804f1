# The command-line program: thin subcommands over shearbox_core.
add_executable(shearbox main.cpp run_command.cpp info_command.cpp bench_command.cpp
  params_command.cpp terminal_progress.cpp)
target_link_libraries(shearbox PRIVATE shearbox_core CLI11::CLI11)
target_compile_options(shearbox PRIVATE ${SHEARBOX_WARNINGS})
