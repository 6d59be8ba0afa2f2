# The skinbake executable: argument parsing and subcommands; the work happens in lib/.
add_executable(skinbake
  main.cpp
  info_command.cpp
  bake_command.cpp
  render_command.cpp
  render_options.cpp
  weights_command.cpp
  diff_command.cpp
  merge_command.cpp
  vat_command.cpp
  batch_command.cpp
  app.cpp
  frame_options.cpp
  memory_option.cpp
  bash_completion.cpp
  printable.cpp
)
target_link_libraries(skinbake PRIVATE skinbake_lib CLI11::CLI11)
