#pragma once
// The ready-made configurations in resources/configs/, with names a user recognises
// ("Teaching demo", "Calibration 40 kPa (x3)").
#include <QString>

#include <filesystem>
#include <vector>

namespace shearbox::gui
{
struct Preset
{
  QString name;
  std::filesystem::path path;
};

/// resources/configs of this source tree (SHEARBOX_RESOURCE_DIR).
std::filesystem::path presets_directory();
/// Every *.toml there: the teaching demo first, then the calibrations by stress.
std::vector<Preset> presets();
/// "demo.toml" -> "Teaching demo", "calibration_40kPa_x3.toml" -> "Calibration 40 kPa (x3)".
QString preset_name(const std::filesystem::path& file);
} // namespace shearbox::gui
