#pragma once
// The run parameters as a form generated from shearbox::parameter_table(): one editor per
// parameter, grouped by section (the part of the key before the dot), the unit beside it and the
// doc string as tooltip. Numbers are shown and typed in the units people think in (kPa, GPa, mm,
// mm/s; io/display_units.hpp), the SI value in the tooltip. Every value goes through
// Parameters::set_from_text, so the form refuses what a config file or --set would refuse.
#include "io/parameters.hpp"

#include <QWidget>

#include <map>
#include <optional>
#include <string>

class QLabel;

namespace shearbox::gui
{
class ParameterForm : public QWidget
{
  Q_OBJECT

public:
  explicit ParameterForm(QWidget* parent = nullptr);

  /// Shows `parameters` in the editors.
  void set_parameters(const Parameters& parameters);
  /// The values in the editors, checked one by one and then together (Parameters::validate()).
  /// On the first invalid value: marks its editor, shows the reason and returns nothing.
  std::optional<Parameters> parameters();
  /// The reason the last parameters() call refused, empty if it accepted.
  [[nodiscard]] QString error_text() const;

  /// Sets the text of one editor as a user would type it (tests, presets); false if unknown key.
  bool set_text(const std::string& key, const QString& text);
  /// Sets one editor from a command-line `--set` value, where a bare number is SI as for
  /// `shearbox run`; returns the reason it is refused, empty if set.
  QString set_from_command_line(const std::string& key, const QString& text);
  [[nodiscard]] QWidget* editor(const std::string& key) const;

signals:
  void edited();

private:
  QString text_of(const std::string& key) const;
  void mark(const std::string& key, bool invalid);
  /// Checks one editor alone as it is edited (the cross-parameter rules wait for Run).
  void check_one(const std::string& key);
  /// Sets `key` in `p` from its editor: a bare number in the editor's unit, or one with its own.
  void set_typed(Parameters& p, const std::string& key) const;
  /// Adds the SI value to the editor's tooltip.
  void show_si_value(const std::string& key, const ParameterValue& value);

  std::map<std::string, QWidget*> editors_;
  std::map<std::string, QString> tips_; ///< each editor's tooltip without its SI value
  QLabel* error_ = nullptr;
};
} // namespace shearbox::gui
