#pragma once
// Renders a FigureRequest to a PNG file with no display, through the same scene builders as the
// GUI (scene::SpecimenScene, scene::CurvePlots).
#include "figure/figure_request.hpp"

namespace shearbox::figure
{
/// Reads the results, renders, writes the image. Throws FigureError (bad request, missing
/// snapshot, existing output) or ResultsFileError (missing or corrupt results file).
FigureReport render_figure(const FigureRequest& request);
} // namespace shearbox::figure
