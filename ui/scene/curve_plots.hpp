#pragma once
// The stress-displacement and dilation curves (the paper's Fig. 5) as two VTK charts side by side:
// shear stress and vertical displacement against horizontal displacement (or shear strain), for
// one or several runs, with lab data overlaid. The same charts serve the GUI's live plots and
// `shearbox figure --kind curves`.
#include "io/lab_reference.hpp"
#include "measure/curve_point.hpp"

#include <vtkChartMatrix.h>
#include <vtkChartXY.h>
#include <vtkSmartPointer.h>

#include <string>
#include <vector>

namespace shearbox::scene
{
struct PlotRun
{
  std::string label;
  std::vector<CurvePoint> curve; ///< every stage; only the shear stage is drawn
  double normal_stress = 0.0;    ///< Pa, target, to find the matching lab peak
  /// Palette colour (replicates of one series share one; -1 = by the run's place) and whether the
  /// run has its own legend entry (a series' second replicate has none).
  int colour = -1;
  bool in_legend = true;
};

enum class CurveAxis
{
  Displacement, ///< horizontal displacement (mm)
  Strain        ///< shear strain and volumetric strain (%)
};

class CurvePlots
{
public:
  CurvePlots();
  void show(const std::vector<PlotRun>& runs, const std::vector<LabCurve>& lab_curves,
            const std::vector<LabPeak>& lab_envelope, CurveAxis axis);
  /// From the next show(): runs that share a palette colour (replicates of one series) are drawn
  /// as their mean line over a shaded band from their lowest to their highest value.
  void set_replicate_bands(bool on) { replicate_bands_ = on; }
  /// Replaces the two charts' titles ("Shear stress", "Dilation").
  void set_titles(const std::string& stress, const std::string& dilation);
  /// Tick-label and legend text in pixels; titles are a little larger.
  void set_font_size(int body);
  /// Pixels the plots are drawn into, vertically (0 = unknown): below a size the y axis titles
  /// take their short form so that none is cut.
  void set_view_height(int pixels) { view_height_ = pixels; }

  [[nodiscard]] vtkChartMatrix* item() const { return matrix_; }
  [[nodiscard]] vtkChartXY* stress_chart() const { return stress_; }
  [[nodiscard]] vtkChartXY* dilation_chart() const { return dilation_; }

private:
  vtkSmartPointer<vtkChartMatrix> matrix_;
  vtkChartXY* stress_ = nullptr;   // owned by matrix_
  vtkChartXY* dilation_ = nullptr; // owned by matrix_
  int body_font_ = 14;
  int view_height_ = 0;
  bool replicate_bands_ = false;
};

/// The shear-stage points of a curve.
std::vector<CurvePoint> shear_stage(const std::vector<CurvePoint>& curve);
} // namespace shearbox::scene
