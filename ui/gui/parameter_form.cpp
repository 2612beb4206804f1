#include "gui/parameter_form.hpp"

#include "io/display_units.hpp"
#include "util/error.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QLabel>
#include <QLineEdit>
#include <QScrollArea>
#include <QVBoxLayout>

namespace shearbox::gui
{
namespace
{
std::string section_of(const std::string& key) { return key.substr(0, key.find('.')); }
std::string name_of(const std::string& key) { return key.substr(key.find('.') + 1); }

/// Whether the form shows `spec` in a unit other than SI, typed without one.
bool numeric(const ParameterSpec& spec)
{
  return spec.type == ParameterType::Real || spec.type == ParameterType::RealList;
}
} // namespace

ParameterForm::ParameterForm(QWidget* parent) : QWidget(parent)
{
  auto* content = new QWidget;
  auto* groups = new QVBoxLayout(content);
  std::map<std::string, QFormLayout*> sections;
  for (const ParameterSpec& spec : parameter_table())
  {
    const std::string section = section_of(spec.key);
    QFormLayout*& form = sections[section];
    if (!form)
    {
      auto* box = new QGroupBox(QString::fromStdString(section));
      form = new QFormLayout(box);
      form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
      groups->addWidget(box);
    }
    QWidget* editor = nullptr;
    if (spec.type == ParameterType::Boolean)
    {
      auto* check = new QCheckBox;
      connect(check, &QCheckBox::toggled, this, &ParameterForm::edited);
      editor = check;
    }
    else if (spec.type == ParameterType::Text && !spec.choices.empty())
    {
      auto* combo = new QComboBox;
      for (const std::string& choice : spec.choices)
        combo->addItem(QString::fromStdString(choice));
      connect(combo, qOverload<int>(&QComboBox::currentIndexChanged), this, &ParameterForm::edited);
      editor = combo;
    }
    else
    {
      auto* line = new QLineEdit;
      const std::string key = spec.key;
      connect(line, &QLineEdit::editingFinished, this, [this, key] { check_one(key); });
      connect(line, &QLineEdit::textEdited, this, &ParameterForm::edited);
      editor = line;
    }
    editor->setObjectName(QString::fromStdString(spec.key));
    QString tip = QString::fromStdString(spec.doc);
    tip += QString("\nkey: %1, default %2").arg(QString::fromStdString(spec.key), QString::fromStdString(format_value(spec.default_value)));
    if (spec.min > -1e299 || spec.max < 1e299)
      tip += QString(", allowed %1 to %2").arg(spec.min, 0, 'g', 6).arg(spec.max, 0, 'g', 6);
    if (numeric(spec) && display_unit(spec).to_si != 1.0)
      tip += QString("\nshown and typed in %1 (another unit may be typed with the number, e.g. "
                     "\"0.16 MPa\"); the config file holds %2")
               .arg(QString::fromStdString(display_unit(spec).name), QString::fromStdString(spec.unit));
    tips_[spec.key] = tip;
    editor->setToolTip(tip);
    const std::string shown_unit = numeric(spec) ? display_unit(spec).name : spec.unit;
    const QString unit = shown_unit.empty() || shown_unit == "-" ? QString()
                                                                 : QString(" (%1)").arg(QString::fromStdString(shown_unit));
    auto* label = new QLabel(QString::fromStdString(name_of(spec.key)) + unit);
    label->setToolTip(tip);
    form->addRow(label, editor);
    editors_[spec.key] = editor;
  }
  groups->addStretch();

  auto* scroll = new QScrollArea;
  scroll->setWidget(content);
  scroll->setWidgetResizable(true);
  error_ = new QLabel;
  error_->setWordWrap(true);
  error_->setStyleSheet("color: #b00020;");
  error_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(error_);
  layout->addWidget(scroll, 1);
  error_->hide();
  set_parameters(Parameters());
}

void ParameterForm::set_parameters(const Parameters& parameters)
{
  for (auto& [key, editor] : editors_)
  {
    const QSignalBlocker block(editor);
    const ParameterValue& value = parameters.value(key);
    if (auto* check = qobject_cast<QCheckBox*>(editor))
      check->setChecked(std::get<bool>(value));
    else if (auto* combo = qobject_cast<QComboBox*>(editor))
      combo->setCurrentText(QString::fromStdString(std::get<std::string>(value)));
    else if (auto* line = qobject_cast<QLineEdit*>(editor))
      line->setText(QString::fromStdString(format_in_display_unit(*find_parameter(key), value)));
    mark(key, false);
    show_si_value(key, value);
  }
  error_->clear();
  error_->hide();
}

QString ParameterForm::text_of(const std::string& key) const
{
  QWidget* editor = editors_.at(key);
  if (auto* check = qobject_cast<QCheckBox*>(editor))
    return check->isChecked() ? "true" : "false";
  if (auto* combo = qobject_cast<QComboBox*>(editor))
    return combo->currentText();
  return qobject_cast<QLineEdit*>(editor)->text();
}

std::optional<Parameters> ParameterForm::parameters()
{
  Parameters p;
  std::string current;
  try
  {
    for (const auto& [key, editor] : editors_)
    {
      current = key;
      set_typed(p, key);
      mark(key, false);
    }
    current.clear();
    p.validate();
  }
  catch (const ConfigError& e)
  {
    if (!current.empty())
      mark(current, true);
    error_->setText(QString::fromStdString(e.what()));
    error_->show();
    return std::nullopt;
  }
  error_->clear();
  error_->hide();
  return p;
}

void ParameterForm::check_one(const std::string& key)
{
  Parameters scratch;
  try
  {
    set_typed(scratch, key);
    mark(key, false);
    show_si_value(key, scratch.value(key));
    error_->clear();
    error_->hide();
  }
  catch (const ConfigError& e)
  {
    mark(key, true);
    error_->setText(QString::fromStdString(e.what()));
    error_->show();
  }
}

void ParameterForm::set_typed(Parameters& p, const std::string& key) const
{
  const ParameterSpec& spec = *find_parameter(key);
  p.set_from_text(key, text_of(key).toStdString(), numeric(spec) ? display_unit(spec).to_si : 1.0);
}

void ParameterForm::show_si_value(const std::string& key, const ParameterValue& value)
{
  const ParameterSpec& spec = *find_parameter(key);
  if (!numeric(spec) || display_unit(spec).to_si == 1.0)
    return;
  editors_.at(key)->setToolTip(tips_.at(key) + QString("\nnow %1 %2").arg(
                                                  QString::fromStdString(format_value(value)),
                                                  QString::fromStdString(spec.unit)));
}

void ParameterForm::mark(const std::string& key, bool invalid)
{
  editors_.at(key)->setStyleSheet(invalid ? "background: #ffd6d6;" : "");
}

QString ParameterForm::error_text() const { return error_->text(); }

bool ParameterForm::set_text(const std::string& key, const QString& text)
{
  const auto it = editors_.find(key);
  if (it == editors_.end())
    return false;
  if (auto* check = qobject_cast<QCheckBox*>(it->second))
    check->setChecked(text == "true");
  else if (auto* combo = qobject_cast<QComboBox*>(it->second))
    combo->setCurrentText(text);
  else
    qobject_cast<QLineEdit*>(it->second)->setText(text);
  check_one(key);
  return true;
}

QString ParameterForm::set_from_command_line(const std::string& key, const QString& text)
{
  const ParameterSpec* spec = find_parameter(key);
  if (!spec || editors_.find(key) == editors_.end())
    return QString("unknown parameter '%1' (see `shearbox params`)").arg(QString::fromStdString(key));
  Parameters scratch;
  try
  {
    scratch.set_from_text(key, text.toStdString());
  }
  catch (const ConfigError& e)
  {
    return QString::fromStdString(e.what());
  }
  set_text(key, QString::fromStdString(format_in_display_unit(*spec, scratch.value(key))));
  return {};
}

QWidget* ParameterForm::editor(const std::string& key) const
{
  const auto it = editors_.find(key);
  return it == editors_.end() ? nullptr : it->second;
}
} // namespace shearbox::gui
