#pragma once
// What `shearbox figure` is asked to draw: the kind (the paper's Figs. 5-7 and a coloured
// specimen), from which results, at which shear displacements, at what size and from where.
#include "io/lab_reference.hpp"
#include "scene/curve_plots.hpp"
#include "scene/scene_options.hpp"

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace shearbox::figure
{
/// A figure that cannot be made as asked; the message names the problem and what is allowed.
class FigureError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// A figure file that cannot be written or would replace one the user has (exit status 3, as for
/// any file problem).
class FigureFileError : public FigureError
{
public:
  using FigureError::FigureError;
};

enum class FigureKind
{
  ForceChains,  ///< Fig. 6: normal contact forces as cylinders, common scale across panels
  Displacement, ///< Fig. 7: particle displacement vectors since the start of shear
  Particles,    ///< the specimen coloured by a quantity
  Curves        ///< Fig. 5: stress and dilation against horizontal displacement
};

/// "force-chains", "displacement", "particles", "curves"; throws FigureError listing them.
FigureKind parse_figure_kind(const std::string& name);
const char* figure_kind_name(FigureKind kind);

struct FigureRequest
{
  FigureKind kind = FigureKind::ForceChains;
  std::vector<std::filesystem::path> results; ///< one file, or several for curves
  std::vector<double> at;                     ///< m; empty = every snapshot (last for displacement)
  std::optional<double> from;                 ///< m, displacement: arrows start at this snapshot
  int width = 1600;
  int height = 1000;
  int dpi = 0;                                ///< 0 = text sized from the image height
  scene::ViewDirection view = scene::ViewDirection::Front;
  std::optional<scene::Slab> slab;
  /// force-chains: N at full chain width (0 = largest force over all panels);
  /// displacement: arrow length per displacement (0 = 1, true length).
  double scale = 0.0;
  double force_threshold = 0.0;               ///< N
  bool chain_lines = false;                   ///< force chains as flat lines in 6 width classes
  scene::ParticleQuantity colour = scene::ParticleQuantity::Radius;
  std::vector<std::filesystem::path> lab_curves;
  /// curves: the lab peaks drawn as levels; unset: the reference study's envelope.
  std::optional<std::vector<LabPeak>> lab_envelope;
  /// curves: draw these instead of reading `results` (a study report's series), with these chart
  /// titles when given.
  std::vector<scene::PlotRun> runs;
  std::string stress_title, dilation_title;
  /// curves: runs of one colour (a series' packing seeds) as their mean and range; the files of
  /// `results` (with no `runs`) as replicates of one test.
  bool replicate_bands = false;
  scene::CurveAxis axis = scene::CurveAxis::Displacement;
  std::filesystem::path out;                  ///< empty = <results dir>/<kind>.png
  bool overwrite = false;
};

struct FigureReport
{
  std::filesystem::path written;
  int panels = 0;
  std::vector<double> displacements; ///< m, of the panels drawn
  double force_scale = 0.0;          ///< N, for force-chains
  std::string backend;
  double read_seconds = 0.0;
  double render_seconds = 0.0;
  double write_seconds = 0.0;
};
} // namespace shearbox::figure
