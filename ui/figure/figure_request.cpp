#include "figure/figure_request.hpp"

namespace shearbox::figure
{
namespace
{
struct KindName
{
  FigureKind kind;
  const char* name;
};
constexpr KindName kind_names[] = {{FigureKind::ForceChains, "force-chains"},
                                   {FigureKind::Displacement, "displacement"},
                                   {FigureKind::Particles, "particles"},
                                   {FigureKind::Curves, "curves"}};
} // namespace

FigureKind parse_figure_kind(const std::string& name)
{
  for (const auto& k : kind_names)
    if (name == k.name)
      return k.kind;
  throw FigureError("unknown figure kind '" + name +
                    "' (allowed: force-chains, displacement, particles, curves)");
}

const char* figure_kind_name(FigureKind kind)
{
  for (const auto& k : kind_names)
    if (k.kind == kind)
      return k.name;
  return "?";
}
} // namespace shearbox::figure
