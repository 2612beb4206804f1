// shearbox gui [CONFIG.toml | RESULTS.h5] [--run]: starts the desktop app (shearbox-gui, built
// beside this program). The command-line program itself never links Qt.
#include "commands.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <memory>

namespace shearbox::app
{
void add_gui_command(CLI::App& app, int& exit_code, const char* argv0)
{
  auto* cmd = app.add_subcommand("gui", "Open the desktop app (same arguments as shearbox-gui: "
                                        "[CONFIG.toml | RESULTS.h5] [--run])");
  cmd->allow_extras();
  cmd->prefix_command();
  cmd->callback(
    [cmd, argv0, &exit_code]
    {
      std::error_code error;
      std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
      if (error)
        self = argv0;
      const auto gui = self.parent_path() / "shearbox-gui";
      std::vector<std::string> args = {gui.string()};
      for (const auto& extra : cmd->remaining())
        args.push_back(extra);
      std::vector<char*> argv;
      for (auto& a : args)
        argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(gui.c_str(), argv.data());
      fmt::print(stderr, "error: cannot start {}: {}\n", gui.string(), std::strerror(errno));
      exit_code = file_error;
    });
}
} // namespace shearbox::app
