#include "gui/gap_panel.hpp"

#include "util/error.hpp"

#include <QComboBox>
#include <QFile>
#include <QHeaderView>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QPixmap>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include <cmath>

namespace shearbox::gui
{
namespace
{
QString number(const QJsonValue& v, int digits = 3)
{
  return v.isDouble() ? QString::number(v.toDouble(), 'g', digits) : QString("–");
}

QTableWidget* table(const QStringList& headers)
{
  auto* t = new QTableWidget(0, headers.size());
  t->setHorizontalHeaderLabels(headers);
  t->setEditTriggers(QAbstractItemView::NoEditTriggers);
  t->verticalHeader()->setVisible(false);
  t->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  return t;
}

void add_row(QTableWidget* t, const QStringList& cells, bool marked)
{
  const int r = t->rowCount();
  t->insertRow(r);
  for (int c = 0; c < cells.size(); ++c)
  {
    auto* item = new QTableWidgetItem(cells[c]);
    if (marked)
      item->setBackground(QColor(253, 232, 228));
    t->setItem(r, c, item);
  }
}
} // namespace

GapPanel::GapPanel(QWidget* parent) : QWidget(parent)
{
  auto* layout = new QVBoxLayout(this);
  verdict_ = new QLabel("Open a gap.json (File > Open) written by `shearbox gap LAB --out DIR` to see where a model "
                        "departs from the lab and which effect explains it.");
  verdict_->setWordWrap(true);
  verdict_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  shrink_ = new QLabel;
  shrink_->setWordWrap(true);
  effects_ = table({"candidate", "fitted", "explained", "ΔBIC"});
  features_ = table({"σn kPa", "feature", "lab", "model", "z"});
  figures_ = new QComboBox;
  figure_ = new QLabel;
  figure_->setAlignment(Qt::AlignCenter);
  figure_->setMinimumHeight(160);
  layout->addWidget(verdict_);
  layout->addWidget(shrink_);
  const auto caption = [](const char* text) {
    auto* l = new QLabel(text);
    l->setWordWrap(true);
    return l;
  };
  layout->addWidget(caption("Candidates, the verdict first:"));
  layout->addWidget(effects_, 2);
  layout->addWidget(caption("Features, lab against the model as it is (marked: beyond 2σ):"));
  layout->addWidget(features_, 3);
  layout->addWidget(figures_);
  layout->addWidget(figure_, 2);
  connect(figures_, qOverload<int>(&QComboBox::currentIndexChanged), this, &GapPanel::show_figure);
}

void GapPanel::open(const std::filesystem::path& file)
{
  QFile in(QString::fromStdString(file.string()));
  if (!in.open(QIODevice::ReadOnly))
    throw ConfigError("cannot open " + file.string());
  QJsonParseError error{};
  const QJsonDocument doc = QJsonDocument::fromJson(in.readAll(), &error);
  if (doc.isNull())
    throw ConfigError(file.string() + " is not JSON: " + error.errorString().toStdString());
  const QJsonObject g = doc.object();
  if (!g.contains("verdict") || !g["effects"].isArray() || !g["features"].isArray())
    throw ConfigError(file.string() + " is not a gap diagnosis (no verdict, effects and features; shearbox gap writes one)");
  dir_ = file.parent_path();

  verdict_->setText("<b>" + g["verdict"].toString().toHtmlEscaped() + "</b>: " + g["verdict_text"].toString().toHtmlEscaped());
  verdict_->setTextFormat(Qt::RichText);
  QStringList held;
  for (const QJsonValue& s : g["held_out_stresses_kPa"].toArray())
    held << QString::number(s.toDouble()) + " kPa";
  shrink_->setText(g["gap_before"].isDouble()
                     ? QString("Normalised gap on the held-out stresses (%1): %2 as it is, %3 %4 (≈ 1: as close as the scatter allows).")
                         .arg(held.join(", "), number(g["gap_before"]), number(g["gap_after"]),
                              g["reran"].toBool() ? "re-run with the verdict" : "(not re-run)")
                     : QString());

  effects_->setRowCount(0);
  for (const QJsonValue& v : g["effects"].toArray())
  {
    const QJsonObject e = v.toObject();
    QStringList values;
    const QJsonObject p = e["parameters"].toObject();
    for (auto it = p.begin(); it != p.end(); ++it)
      values << it.key().section('.', -1) + " = " + number(it.value());
    add_row(effects_,
            {e["name"].toString(), values.join(", "),
             e["explained_fraction"].isDouble() ? QString::number(100 * e["explained_fraction"].toDouble(), 'f', 0) + " %" : "–",
             QString::number(e["delta_bic"].toDouble(), 'f', 1)},
            effects_->rowCount() == 0);
  }
  features_->setRowCount(0);
  significant_ = 0;
  for (const QJsonValue& s : g["features"].toArray())
  {
    const QJsonObject stress = s.toObject();
    const QString sigma = QString::number(stress["normal_stress_kPa"].toDouble()) + (stress["fitted"].toBool() ? "" : " (held out)");
    for (const QJsonValue& f : stress["features"].toArray())
    {
      const QJsonObject x = f.toObject();
      const bool marked = x["significant"].toBool();
      significant_ += marked;
      const double z = x["sigma"].toDouble() > 0 ? x["difference"].toDouble() / x["sigma"].toDouble() : 0.0;
      add_row(features_, {sigma, x["name"].toString(), number(x["lab"]), number(x["sim"]), QString::number(z, 'f', 1)},
              marked);
    }
  }
  figures_->blockSignals(true);
  figures_->clear();
  for (const QJsonValue& s : g["normal_stresses_kPa"].toArray())
  {
    const QString name = QString("gap_%1kPa.png").arg(s.toDouble());
    if (std::filesystem::exists(dir_ / name.toStdString()))
      figures_->addItem(QString("curves at %1 kPa").arg(s.toDouble()), name);
  }
  figures_->blockSignals(false);
  show_figure(0);
}

void GapPanel::show_figure(int index)
{
  if (index < 0 || index >= figures_->count())
  {
    figure_->clear();
    return;
  }
  const QPixmap image(QString::fromStdString((dir_ / figures_->itemData(index).toString().toStdString()).string()));
  figure_->setPixmap(image.scaledToWidth(std::max(200, width() - 20), Qt::SmoothTransformation));
}

QString GapPanel::verdict() const { return verdict_->text(); }
int GapPanel::effect_count() const { return effects_->rowCount(); }
int GapPanel::figure_count() const { return figures_->count(); }
} // namespace shearbox::gui
