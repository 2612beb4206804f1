#pragma once
// Loading PNG pictures and comparing them with a baseline under a tolerance (F3D's rule: a
// missing baseline writes the new picture and fails, so that a person reviews and promotes it).
#include <gtest/gtest.h>
#include <vtkImageData.h>
#include <vtkPNGReader.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace shearbox::test_support
{
struct Picture
{
  vtkSmartPointer<vtkImageData> image;
  int width = 0;
  int height = 0;
  int channels = 0;

  /// Channel `c` of pixel (x, y), y counted from the bottom row as VTK stores it.
  [[nodiscard]] int at(int x, int y, int c) const
  {
    return static_cast<int>(image->GetScalarComponentAsDouble(x, y, 0, c));
  }
  /// A pixel that is clearly drawn on (not the white background or the faint box panels).
  [[nodiscard]] bool ink(int x, int y) const
  {
    int darkest = 255;
    for (int c = 0; c < std::min(channels, 3); ++c)
      darkest = std::min(darkest, at(x, y, c));
    return darkest < 200;
  }
  [[nodiscard]] double ink_fraction() const
  {
    long count = 0;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x)
        count += ink(x, y) ? 1 : 0;
    return static_cast<double>(count) / (static_cast<double>(width) * height);
  }
};

inline Picture load_png(const std::filesystem::path& path)
{
  Picture p;
  auto reader = vtkSmartPointer<vtkPNGReader>::New();
  if (!std::filesystem::exists(path) || !reader->CanReadFile(path.c_str()))
    return p;
  reader->SetFileName(path.c_str());
  reader->Update();
  p.image = reader->GetOutput();
  int dims[3];
  p.image->GetDimensions(dims);
  p.width = dims[0];
  p.height = dims[1];
  p.channels = p.image->GetNumberOfScalarComponents();
  return p;
}

/// Passes if at most 0.5 % of the pixels differ by more than 48 levels in some channel and the
/// mean difference is below 2 levels. A missing baseline is written beside the test output.
inline ::testing::AssertionResult matches_baseline(const std::filesystem::path& rendered,
                                                   const std::filesystem::path& baseline,
                                                   const std::filesystem::path& new_baselines)
{
  const Picture got = load_png(rendered);
  if (!got.image)
    return ::testing::AssertionFailure() << "no picture at " << rendered;
  if (!std::filesystem::exists(baseline))
  {
    std::filesystem::create_directories(new_baselines);
    const auto copy = new_baselines / baseline.filename();
    std::filesystem::copy_file(rendered, copy, std::filesystem::copy_options::overwrite_existing);
    return ::testing::AssertionFailure()
           << "no baseline " << baseline << "; look at " << copy
           << " and copy it there if it is right";
  }
  const Picture want = load_png(baseline);
  if (want.width != got.width || want.height != got.height || want.channels != got.channels)
    return ::testing::AssertionFailure() << "size " << got.width << "x" << got.height << " vs baseline "
                                         << want.width << "x" << want.height;
  long differing = 0;
  double total = 0.0;
  for (int y = 0; y < got.height; ++y)
    for (int x = 0; x < got.width; ++x)
    {
      int worst = 0;
      for (int c = 0; c < got.channels; ++c)
      {
        const int d = std::abs(got.at(x, y, c) - want.at(x, y, c));
        worst = std::max(worst, d);
        total += d;
      }
      differing += worst > 48 ? 1 : 0;
    }
  const double pixels = static_cast<double>(got.width) * got.height;
  const double fraction = static_cast<double>(differing) / pixels;
  const double mean = total / (pixels * got.channels);
  if (fraction > 0.005 || mean > 2.0)
    return ::testing::AssertionFailure() << rendered << " differs from " << baseline << ": "
                                         << 100.0 * fraction << " % of pixels, mean difference "
                                         << mean << " levels";
  return ::testing::AssertionSuccess() << 100.0 * fraction << " % differing, mean " << mean;
}
} // namespace shearbox::test_support
