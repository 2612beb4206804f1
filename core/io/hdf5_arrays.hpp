#pragma once
// Numeric arrays stored as HDF5 datasets: `rows` x `cols`, 1-D when cols == 0, each with a "unit"
// attribute. Readers check that a dataset exists, is numeric and has the expected shape, and throw
// FileProblem naming it. Call inside a QuietHdf5 scope.
#include "model/vec3.hpp"

#include <H5Cpp.h>

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace shearbox::hdf5
{
// Only the index pairs are compressed: shuffle + deflate 1 shrinks them to ~40 %, whereas the
// floating-point arrays shrink by only ~15 % for ~12x the write time (measured for 20 000
// particles x 5 snapshots: 0.06 s raw, 0.8 s all compressed; see docs/results_format.md).
// Small arrays stay contiguous, which also covers empty ones (0-row contiguous datasets are fine).
enum class Compression
{
  None,
  Large ///< chunked + shuffle + deflate when at least compress_min_elements
};
inline constexpr hsize_t compress_min_elements = 4096;

/// Creates dataset `name` of `file_type` in `group` from `rows` x `cols` values of `memory_type`
/// at `data`, with its "unit" attribute.
H5::DataSet write_array(H5::Group& group,
                        const std::string& name,
                        const H5::DataType& file_type,
                        const H5::DataType& memory_type,
                        const void* data,
                        hsize_t rows,
                        hsize_t cols,
                        const std::string& unit,
                        Compression compression = Compression::None);

/// f64, 1-D.
H5::DataSet write_real_array(H5::Group& group,
                             const std::string& name,
                             const std::vector<double>& values,
                             const std::string& unit);
/// i64, 1-D.
H5::DataSet write_int_array(H5::Group& group,
                            const std::string& name,
                            const std::vector<std::int64_t>& values,
                            const std::string& unit);
/// f64, n x 3.
void write_vec3_array(H5::Group& group,
                      const std::string& name,
                      const std::vector<Vec3>& values,
                      const std::string& unit);
/// i32, n x 2, unit "-", compressed when large.
void write_pair_array(H5::Group& group,
                      const std::string& name,
                      const std::vector<std::array<std::int32_t, 2>>& values);

/// Opens group `name` of `parent`; throws FileProblem if there is none.
H5::Group open_group(const H5::Group& parent, const std::string& name);

/// Opens a numeric dataset of `cols` columns (1-D for cols == 0) and returns it with its row count.
std::pair<H5::DataSet, hsize_t> open_array(const H5::Group& group,
                                           const std::string& name,
                                           hsize_t cols);

/// Reads a dataset of `cols` columns into rows of type `Row` (`cols` values of `memory_type`).
template<class Row>
std::vector<Row> read_rows(const H5::Group& group,
                           const std::string& name,
                           hsize_t cols,
                           const H5::PredType& memory_type)
{
  auto [dataset, rows] = open_array(group, name, cols);
  std::vector<Row> values(rows);
  if (rows > 0)
    dataset.read(values.data(), memory_type);
  return values;
}

/// Accepts any numeric type, converted.
std::vector<double> read_real_array(const H5::Group& group, const std::string& name);
std::vector<Vec3> read_vec3_array(const H5::Group& group, const std::string& name);
std::vector<std::array<std::int32_t, 2>> read_pair_array(const H5::Group& group,
                                                         const std::string& name);
} // namespace shearbox::hdf5
