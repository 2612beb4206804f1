#pragma once
// The laboratory side of a gap diagnosis: a folder of direct shear tests, one CSV file each
// (shear_displacement_mm, shear_stress_kPa, vertical_displacement_mm, normal_stress_kPa), with an
// optional dataset.toml of what the lab knows of its test; or only peak (and residual) points
// per normal stress, as resources/reference/lab_envelope.csv. See docs/gap.md.
#include "study/study_spec.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace shearbox
{
/// One lab test, in SI units. A point of an envelope file has no curve, only its peak (and
/// residual, where the file gives one).
struct LabTest
{
  std::filesystem::path file;
  std::string label;
  double normal_stress = 0.0; ///< Pa: the median of its normal_stress_kPa column
  std::vector<double> shear_displacement, shear_stress, vertical_displacement; ///< m, Pa, m
  bool has_curve = true;
  double peak_shear_stress = 0.0;     ///< Pa, envelope points only
  double residual_shear_stress = -1.0; ///< Pa, envelope points only; < 0: not given
};

/// How precisely the lab measured (one standard deviation of a reading).
struct LabUncertainty
{
  double shear_stress = 1.0e3;          ///< Pa
  double vertical_displacement = 5.0e-6; ///< m
};

struct LabDataset
{
  std::filesystem::path source; ///< the folder, or the envelope file
  std::vector<LabTest> tests;   ///< by increasing normal stress
  bool envelope_only = false;
  /// From dataset.toml: the test's box, grains, porosity and shear velocity in the config's keys.
  Overrides known;
  LabUncertainty uncertainty;
  /// What a reader of the diagnosis should know of the data (a cap that only goes down).
  std::vector<std::string> notes;
  /// Every file the reader opened (a blind benchmark checks that no answer key is among them).
  std::vector<std::filesystem::path> files_read;
};

/// The dataset's tests by normal stress, ascending: a test within 2 % of the next lower one is its
/// replicate (in the same group).
std::vector<std::vector<const LabTest*>> lab_stress_groups(const LabDataset& lab);

/// The mean normal stress of a group of tests (Pa).
double mean_normal_stress(const std::vector<const LabTest*>& group);

/// The normal stresses of the dataset's tests, ascending: each group's mean (lab_stress_groups).
std::vector<double> lab_normal_stresses(const LabDataset& lab);

/// Reads a lab folder (every *.csv in it but hidden files, and dataset.toml if present) or one
/// envelope CSV file. Throws ConfigError naming every problem found, one per line: no tests, a
/// missing column or value, displacements that do not increase, the slips of unit and sign that
/// would change what the model runs (metres, centimetres or micrometres for millimetres, pascals
/// or megapascals for kilopascals, a shear counted negative, two stresses in one file, ...), a
/// single normal stress, an unknown dataset.toml key (docs/gap.md, "The lab data", lists them).
/// What is read but should be known goes to `notes`.
LabDataset read_lab_dataset(const std::filesystem::path& source);
} // namespace shearbox
