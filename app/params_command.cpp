// shearbox params: the parameter table as documentation or as a TOML template.
#include "commands.hpp"

#include "io/config.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace shearbox::app
{
void add_params_command(CLI::App& app, int& exit_code)
{
  auto format = std::make_shared<std::string>("markdown");
  CLI::App* cmd = app.add_subcommand("params", "List every parameter with unit, default and meaning");
  cmd->add_option("--format", *format, "markdown (default) or toml (a complete config with defaults)")
    ->check(CLI::IsMember({"markdown", "toml"}));
  cmd->callback(
    [format, &exit_code]
    {
      if (*format == "toml")
        fmt::print("{}", to_toml(Parameters()));
      else
      {
        fmt::print("| key | unit | default | meaning |\n|---|---|---|---|\n");
        for (const ParameterSpec& s : parameter_table())
        {
          std::string doc = s.doc;
          if (!s.choices.empty())
            doc += fmt::format(" (one of: {})", fmt::join(s.choices, ", "));
          fmt::print("| `{}` | {} | {} | {} |\n", s.key, s.unit, format_value(s.default_value), doc);
        }
      }
      exit_code = 0;
    });
}
} // namespace shearbox::app
