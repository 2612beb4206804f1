#include "gui/presets.hpp"

#include <QRegularExpression>

#include <algorithm>

namespace shearbox::gui
{
std::filesystem::path presets_directory()
{
  return std::filesystem::path(SHEARBOX_RESOURCE_DIR) / "configs";
}

QString preset_name(const std::filesystem::path& file)
{
  const QString stem = QString::fromStdString(file.stem().string());
  if (stem == "demo")
    return "Teaching demo";
  static const QRegularExpression calibration("^calibration_(\\d+)kPa(_x(\\d+))?$");
  if (const auto m = calibration.match(stem); m.hasMatch())
    return QString("Calibration %1 kPa%2").arg(m.captured(1), m.captured(3).isEmpty() ? QString() : QString(" (x%1)").arg(m.captured(3)));
  return stem;
}

std::vector<Preset> presets()
{
  std::vector<Preset> list;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(presets_directory(), error))
    if (entry.path().extension() == ".toml")
      list.push_back({preset_name(entry.path()), entry.path()});
  // Demo first, then by scale and stress ("x3" after full size, 40 < 80 < 160).
  auto order = [](const Preset& p)
  {
    const std::string stem = p.path.stem().string();
    const bool demo = stem == "demo";
    const bool scaled = stem.find("_x") != std::string::npos;
    const int stress = std::atoi(stem.c_str() + std::min(stem.find_first_of("0123456789"), stem.size()));
    return std::tuple(!demo, scaled, stress, stem);
  };
  std::sort(list.begin(), list.end(), [&](const Preset& a, const Preset& b) { return order(a) < order(b); });
  return list;
}
} // namespace shearbox::gui
