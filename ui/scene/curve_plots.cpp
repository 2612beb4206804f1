#include "scene/curve_plots.hpp"

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkFloatArray.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotArea.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>
#include <vtkVector.h>

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <array>
#include <optional>
#include <utility>

namespace shearbox::scene
{
namespace
{
constexpr std::array<std::array<unsigned char, 3>, 6> palette = {{
  {31, 119, 180}, {214, 39, 40}, {44, 160, 44}, {148, 103, 189}, {255, 127, 14}, {23, 190, 207}}};

/// A table of equally long named columns, as the charts take their data.
vtkSmartPointer<vtkTable> table_of(const std::vector<std::pair<std::string, const std::vector<double>*>>& columns)
{
  auto table = vtkSmartPointer<vtkTable>::New();
  for (const auto& [name, values] : columns)
  {
    auto column = vtkSmartPointer<vtkFloatArray>::New();
    column->SetName(name.c_str());
    table->AddColumn(column);
  }
  const std::size_t rows = columns.front().second->size();
  table->SetNumberOfRows(static_cast<vtkIdType>(rows));
  for (std::size_t k = 0; k < rows; ++k)
    for (std::size_t c = 0; c < columns.size(); ++c)
      table->SetValue(static_cast<vtkIdType>(k), static_cast<vtkIdType>(c), (*columns[c].second)[k]);
  return table;
}

vtkPlot* add_line(vtkChartXY* chart, const std::string& label, const std::vector<double>& x,
                  const std::vector<double>& y, const std::array<unsigned char, 3>& colour, bool dashed)
{
  vtkPlot* line = chart->AddPlot(vtkChart::LINE);
  line->SetInputData(table_of({{"x", &x}, {label, &y}}), 0, 1);
  line->SetColor(colour[0], colour[1], colour[2], 255);
  line->SetWidth(dashed ? 1.5f : 2.0f);
  line->SetLabel(label);
  if (dashed)
    line->GetPen()->SetLineType(vtkPen::DASH_LINE);
  return line;
}

/// The region between lo and hi over x, filled in a light shade of the colour, without a legend entry.
void add_area(vtkChartXY* chart, const std::vector<double>& x, const std::vector<double>& lo,
              const std::vector<double>& hi, const std::array<unsigned char, 3>& colour)
{
  auto* area = vtkPlotArea::SafeDownCast(chart->AddPlot(vtkChart::AREA));
  area->SetInputData(table_of({{"x", &x}, {"lo", &lo}, {"hi", &hi}}));
  area->SetInputArray(0, "x");
  area->SetInputArray(1, "lo");
  area->SetInputArray(2, "hi");
  area->SetColor(colour[0], colour[1], colour[2], 60);
  area->SetLegendVisibility(false);
}

/// y of the polyline (x, y) at u, x ascending; the end values beyond its ends.
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double u)
{
  const auto above = std::lower_bound(x.begin(), x.end(), u);
  if (above == x.begin())
    return y.front();
  if (above == x.end())
    return y.back();
  const std::size_t k = static_cast<std::size_t>(above - x.begin());
  const double t = x[k] > x[k - 1] ? (u - x[k - 1]) / (x[k] - x[k - 1]) : 1.0;
  return y[k - 1] + t * (y[k] - y[k - 1]);
}

/// Puts the legend in the corner of the plot where the fewest points of its lines lie (bottom
/// right when there is a tie), so that it never hides where a curve ends: a dense specimen's
/// dilation ends top right, a loose one's bottom right.
void place_legend(vtkChartXY* chart)
{
  std::vector<std::array<double, 2>> points;
  for (vtkIdType p = 0; p < chart->GetNumberOfPlots(); ++p)
    if (vtkTable* table = chart->GetPlot(p)->GetInput())
      for (vtkIdType row = 0; row < table->GetNumberOfRows(); ++row)
        points.push_back({table->GetValue(row, 0).ToDouble(), table->GetValue(row, 1).ToDouble()});
  if (points.empty())
    return;
  std::array<double, 2> low = points[0], high = points[0];
  for (const auto& q : points)
    for (int a = 0; a < 2; ++a)
    {
      low[a] = std::min(low[a], q[a]);
      high[a] = std::max(high[a], q[a]);
    }
  // Corners as (right?, top?), bottom right first; each spans 45 % of the width, 30 % of the height.
  constexpr std::array<std::array<bool, 2>, 4> corners = {{{true, false}, {true, true}, {false, true}, {false, false}}};
  int best = 0;
  std::size_t fewest = points.size() + 1;
  for (int c = 0; c < 4; ++c)
  {
    std::size_t inside = 0;
    for (const auto& q : points)
    {
      const double u = high[0] > low[0] ? (q[0] - low[0]) / (high[0] - low[0]) : 0.5;
      const double v = high[1] > low[1] ? (q[1] - low[1]) / (high[1] - low[1]) : 0.5;
      inside += (corners[c][0] ? u > 0.55 : u < 0.45) && (corners[c][1] ? v > 0.7 : v < 0.3);
    }
    if (inside < fewest)
    {
      fewest = inside;
      best = c;
    }
  }
  chart->GetLegend()->SetHorizontalAlignment(corners[best][0] ? vtkChartLegend::RIGHT : vtkChartLegend::LEFT);
  chart->GetLegend()->SetVerticalAlignment(corners[best][1] ? vtkChartLegend::TOP : vtkChartLegend::BOTTOM);
}

void style(vtkChartXY* chart, const char* x_title, const char* y_title)
{
  chart->GetAxis(vtkAxis::BOTTOM)->SetTitle(x_title);
  chart->GetAxis(vtkAxis::LEFT)->SetTitle(y_title);
  chart->SetShowLegend(true);
  chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
  chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::BOTTOM);
}
} // namespace

std::vector<CurvePoint> shear_stage(const std::vector<CurvePoint>& curve)
{
  const auto& names = stage_names();
  const int shear = static_cast<int>(std::find(names.begin(), names.end(), "shear") - names.begin());
  std::vector<CurvePoint> points;
  for (const auto& p : curve)
    if (p.stage == shear)
      points.push_back(p);
  return points;
}

CurvePlots::CurvePlots() : matrix_(vtkSmartPointer<vtkChartMatrix>::New())
{
  matrix_->SetSize(vtkVector2i(2, 1));
  matrix_->SetGutter(vtkVector2f(90.0f, 30.0f));
  stress_ = vtkChartXY::SafeDownCast(matrix_->GetChart(vtkVector2i(0, 0)));
  dilation_ = vtkChartXY::SafeDownCast(matrix_->GetChart(vtkVector2i(1, 0)));
  set_font_size(14);
}

void CurvePlots::set_font_size(int body)
{
  body_font_ = body;
  // Room for the axis titles outside the plot areas.
  matrix_->SetBorders(4 * body, 4 * body, body, 3 * body);
  for (vtkChartXY* chart : {stress_, dilation_})
  {
    for (int a : {vtkAxis::BOTTOM, vtkAxis::LEFT})
    {
      chart->GetAxis(a)->GetTitleProperties()->SetFontSize(body + 2);
      chart->GetAxis(a)->GetLabelProperties()->SetFontSize(body);
    }
    chart->GetLegend()->GetLabelProperties()->SetFontSize(body);
    chart->GetTitleProperties()->SetFontSize(body + 3);
  }
}

void CurvePlots::set_titles(const std::string& stress, const std::string& dilation)
{
  stress_->SetTitle(stress);
  dilation_->SetTitle(dilation);
}

void CurvePlots::show(const std::vector<PlotRun>& runs, const std::vector<LabCurve>& lab_curves,
                      const std::vector<LabPeak>& lab_envelope, CurveAxis axis)
{
  stress_->ClearPlots();
  dilation_->ClearPlots();
  const bool strain = axis == CurveAxis::Strain;
  // A y title longer than its axis is cut at both ends: the short form where the long one would be.
  const auto y_title = [this](const char* full, const char* brief)
  {
    const double plot_height = view_height_ - 8.0 * body_font_; // borders and the chart title
    const double text_length = 0.6 * (body_font_ + 2) * static_cast<double>(std::strlen(full));
    return view_height_ <= 0 || text_length <= plot_height ? full : brief;
  };
  const char* x_title = strain ? "shear strain (%)" : "horizontal displacement (mm)";
  style(stress_, x_title, y_title("shear stress (kPa)", "stress (kPa)"));
  style(dilation_, x_title,
        strain ? y_title("volumetric strain (%, + dilation)", "dilation (%)")
               : y_title("vertical displacement (mm, + dilation)", "dilation (mm)"));
  stress_->SetTitle("Shear stress");
  dilation_->SetTitle("Dilation");

  // One pass over each run's shear stage: its curves, where it ends, its lab peak, and the
  // specimen height h0 = d / strain of the first run that has one (for lab curves in strain mode).
  struct Line
  {
    std::vector<double> x, tau, dz;
  };
  std::vector<Line> lines(runs.size());
  std::vector<double> end(runs.size(), 0.0);
  std::vector<std::optional<LabPeak>> peak(runs.size());
  double height = 0.0;
  for (std::size_t r = 0; r < runs.size(); ++r)
  {
    for (const auto& p : shear_stage(runs[r].curve))
    {
      lines[r].x.push_back(strain ? 100.0 * p.shear_strain : 1e3 * p.shear_displacement);
      lines[r].tau.push_back(1e-3 * p.shear_stress);
      lines[r].dz.push_back(strain ? 100.0 * p.volumetric_strain : 1e3 * p.vertical_displacement);
      if (height == 0.0 && p.shear_strain > 0.0)
        height = p.shear_displacement / p.shear_strain;
    }
    end[r] = lines[r].x.empty() ? 0.0 : lines[r].x.back();
    peak[r] = lab_peak_at(lab_envelope, runs[r].normal_stress);
  }
  // Each run as its line; with bands, the runs that share a colour (a series' packing seeds) as
  // their mean and, shaded, their range, up to where the shortest of them ends.
  std::vector<bool> drawn(runs.size(), false);
  for (std::size_t r = 0; r < runs.size(); ++r)
  {
    if (drawn[r])
      continue;
    const auto& colour = palette[static_cast<std::size_t>(runs[r].colour >= 0 ? runs[r].colour : int(r)) % palette.size()];
    std::vector<std::size_t> group{r};
    if (replicate_bands_ && runs[r].colour >= 0 && lines[r].x.size() >= 2)
      for (std::size_t o = r + 1; o < runs.size(); ++o)
        if (runs[o].colour == runs[r].colour && lines[o].x.size() >= 2)
          group.push_back(o);
    if (group.size() == 1)
    {
      for (vtkPlot* line : {add_line(stress_, runs[r].label, lines[r].x, lines[r].tau, colour, false),
                            add_line(dilation_, runs[r].label, lines[r].x, lines[r].dz, colour, false)})
        line->SetLegendVisibility(runs[r].in_legend);
      drawn[r] = true;
      continue;
    }
    double common_end = lines[r].x.back();
    std::string label = runs[r].label;
    bool in_legend = false;
    for (std::size_t g : group)
    {
      common_end = std::min(common_end, lines[g].x.back());
      if (runs[g].in_legend && !in_legend)
        label = runs[g].label;
      in_legend = in_legend || runs[g].in_legend;
      drawn[g] = true;
    }
    for (std::size_t g : group)
      end[g] = common_end; // the axis and the lab level end with the band
    std::vector<double> u;
    for (double x : lines[r].x)
      if (x <= common_end)
        u.push_back(x);
    for (const auto& [chart, member] : {std::pair{stress_, &Line::tau}, std::pair{dilation_, &Line::dz}})
    {
      std::vector<double> lo(u.size()), hi(u.size()), mean(u.size());
      for (std::size_t k = 0; k < u.size(); ++k)
      {
        lo[k] = hi[k] = interpolate(lines[r].x, lines[r].*member, u[k]);
        double sum = 0.0;
        for (std::size_t g : group)
        {
          const double y = interpolate(lines[g].x, lines[g].*member, u[k]);
          lo[k] = std::min(lo[k], y);
          hi[k] = std::max(hi[k], y);
          sum += y;
        }
        mean[k] = sum / double(group.size());
      }
      add_area(chart, u, lo, hi, colour);
      add_line(chart, label, u, mean, colour, false)->SetLegendVisibility(in_legend);
    }
  }
  // The lab peak at each run's normal stress as a dashed level, once per normal stress: in the
  // run's colour, or grey when several runs share it (a study at one normal stress would otherwise
  // list the same level once per run).
  for (std::size_t r = 0; r < runs.size(); ++r)
  {
    if (!peak[r])
      continue;
    bool drawn_before = false;
    int sharing = 0;
    double level_end = 0.0;
    for (std::size_t o = 0; o < runs.size(); ++o)
      if (peak[o] && peak[o]->normal_stress == peak[r]->normal_stress)
      {
        drawn_before = drawn_before || o < r;
        ++sharing;
        level_end = std::max(level_end, end[o]);
      }
    if (drawn_before || level_end <= 0.0)
      continue;
    constexpr std::array<unsigned char, 3> shared_grey = {90, 90, 90};
    const double level = 1e-3 * peak[r]->peak_shear_stress;
    add_line(stress_, fmt::format("lab peak at {:g} kPa", 1e-3 * peak[r]->normal_stress),
             {0.0, level_end}, {level, level}, sharing > 1 ? shared_grey : palette[r % palette.size()],
             true);
  }
  // Lab curves come against displacement; in strain mode they are divided by h0, and left out
  // when no run gives it.
  const double x_factor = strain ? (height > 0.0 ? 100.0 / height : 0.0) : 1e3;
  double x_end = end.empty() ? 0.0 : *std::max_element(end.begin(), end.end());
  for (std::size_t c = 0; c < lab_curves.size() && x_factor > 0.0; ++c)
  {
    const auto& lab = lab_curves[c];
    const auto& colour = palette[(runs.size() + c) % palette.size()];
    std::vector<double> x, tau, dz;
    for (std::size_t k = 0; k < lab.shear_displacement.size(); ++k)
    {
      x.push_back(x_factor * lab.shear_displacement[k]);
      tau.push_back(1e-3 * lab.shear_stress[k]);
    }
    x_end = std::max(x_end, x.empty() ? 0.0 : *std::max_element(x.begin(), x.end()));
    add_line(stress_, "lab: " + lab.label, x, tau, colour, true);
    if (lab.vertical_displacement.size() == lab.shear_displacement.size())
    {
      for (double v : lab.vertical_displacement)
        dz.push_back(x_factor * v); // mm, or % of the height like the volumetric strain
      add_line(dilation_, "lab: " + lab.label, x, dz, colour, true);
    }
  }
  for (vtkChartXY* chart : {stress_, dilation_})
  {
    chart->RecalculateBounds();
    // The x axis ends where the data end (left to itself it rounds 8 mm up to 9).
    vtkAxis* x_axis = chart->GetAxis(vtkAxis::BOTTOM);
    if (x_end > 0.0)
    {
      x_axis->SetBehavior(vtkAxis::FIXED);
      x_axis->SetRange(0.0, x_end);
    }
    else
      x_axis->SetBehavior(vtkAxis::AUTO);
    place_legend(chart);
  }
}
} // namespace shearbox::scene
