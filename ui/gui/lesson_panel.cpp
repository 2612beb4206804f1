#include "gui/lesson_panel.hpp"

#include "study/study_cases.hpp"
#include "util/error.hpp"

#include <QComboBox>
#include <QFile>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QTextBrowser>
#include <QVBoxLayout>

#include <algorithm>
#include <cstdlib>

namespace shearbox::gui
{
std::filesystem::path lessons_directory()
{
  // SHEARBOX_LESSONS_DIR: a teacher's own lessons (and the tests' short ones).
  if (const char* own = std::getenv("SHEARBOX_LESSONS_DIR"); own != nullptr && *own != '\0')
    return own;
  return std::filesystem::path(SHEARBOX_RESOURCE_DIR) / "lessons";
}

namespace
{
QString run_label(const StudyCase& c)
{
  if (!c.case_name.empty())
    return QString::fromStdString(c.case_name);
  QStringList parts;
  for (const auto& [key, value] : c.varied)
  {
    const auto dot = key.rfind('.');
    const QString name = QString::fromStdString(dot == std::string::npos ? key : key.substr(dot + 1));
    if (key == "test.normal_stress")
      parts << QString("%1 kPa").arg(std::get<double>(value) / 1e3, 0, 'g', 4);
    else
      parts << QString("%1 = %2").arg(name, QString::fromStdString(format_case_value(value)));
  }
  return parts.isEmpty() ? QString::fromStdString(c.name) : parts.join(", ");
}
} // namespace

LessonPanel::LessonPanel(QWidget* parent) : QWidget(parent)
{
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(lessons_directory(), error))
    if (entry.path().extension() == ".toml")
    {
      QString title = QString::fromStdString(entry.path().stem().string()).replace('_', ' ');
      try
      {
        const StudySpec spec = load_study(entry.path());
        if (!spec.description.empty())
          title = QString::fromStdString(spec.description);
      }
      catch (const ConfigError&)
      {
        title += " (cannot be read)";
      }
      lessons_.push_back({title, entry.path()});
    }
  std::sort(lessons_.begin(), lessons_.end(), [](const Lesson& a, const Lesson& b) { return a.file < b.file; });

  choice_ = new QComboBox;
  for (const Lesson& l : lessons_)
    choice_->addItem(l.title);
  choice_->setToolTip("The lessons in resources/lessons/: each a small study with a text of what to look for");
  text_ = new QTextBrowser;
  text_->setOpenExternalLinks(false);
  run_ = new QPushButton("Run the lesson");
  run_->setToolTip("Runs its tests one after the other on all cores; their curves stay on the plots");
  shown_ = new QComboBox;
  shown_->setToolTip("Show a finished run of the lesson in the 3D view (and the Replay tab)");
  shown_->setEnabled(false);
  status_ = new QLabel;

  auto* row = new QHBoxLayout;
  row->addWidget(run_);
  row->addWidget(new QLabel("show"));
  row->addWidget(shown_, 1);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(choice_);
  layout->addWidget(text_, 1);
  layout->addLayout(row);
  layout->addWidget(status_);

  connect(choice_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { show_text(); });
  connect(run_, &QPushButton::clicked, this, &LessonPanel::runRequested);
  connect(shown_, qOverload<int>(&QComboBox::activated), this, &LessonPanel::showRequested);
  show_text();
}

int LessonPanel::lesson_count() const { return static_cast<int>(lessons_.size()); }

void LessonPanel::select(int index) { choice_->setCurrentIndex(index); }

QString LessonPanel::title() const { return choice_->currentText(); }

QString LessonPanel::text() const { return text_->toPlainText(); }

void LessonPanel::show_text()
{
  const int k = choice_->currentIndex();
  if (k < 0 || k >= lesson_count())
  {
    text_->setPlainText("No lessons found in " + QString::fromStdString(lessons_directory().string()));
    run_->setEnabled(false);
    return;
  }
  QFile file(QString::fromStdString(std::filesystem::path(lessons_[std::size_t(k)].file).replace_extension(".md").string()));
  if (file.open(QIODevice::ReadOnly | QIODevice::Text))
    text_->setMarkdown(QString::fromUtf8(file.readAll()));
  else
    text_->setPlainText(lessons_[std::size_t(k)].title);
  run_->setEnabled(true);
}

std::vector<LessonRun> LessonPanel::runs() const
{
  const int k = choice_->currentIndex();
  if (k < 0 || k >= lesson_count())
    return {};
  std::vector<LessonRun> out;
  for (const StudyCase& c : expand_cases(load_study(lessons_[std::size_t(k)].file)))
    out.push_back({run_label(c), case_parameters(c)});
  return out;
}

void LessonPanel::clear_finished()
{
  results_.clear();
  shown_->clear();
  shown_->setEnabled(false);
}

void LessonPanel::add_finished(const QString& label, std::shared_ptr<const RunResult> result)
{
  results_.push_back(std::move(result));
  shown_->addItem(label);
  shown_->setEnabled(true);
}

std::shared_ptr<const RunResult> LessonPanel::finished(int index) const
{
  return index >= 0 && index < finished_count() ? results_[std::size_t(index)] : nullptr;
}

void LessonPanel::set_status(const QString& text)
{
  status_->setText(text);
  run_->setEnabled(text.isEmpty() && lesson_count() > 0);
}
} // namespace shearbox::gui
