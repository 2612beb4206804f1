#include "io/hdf5_arrays.hpp"

#include "io/hdf5_attributes.hpp"
#include "io/hdf5_errors.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace shearbox::hdf5
{
namespace
{
constexpr hsize_t chunk_elements = 65536; // 256-512 KiB chunks, within HDF5's 1 MiB chunk cache
constexpr int deflate_level = 1;

// Arrays of Vec3 and of index pairs go to and from HDF5 without copying, as rows of a 2-D array.
static_assert(sizeof(Vec3) == 3 * sizeof(double));
static_assert(sizeof(std::array<std::int32_t, 2>) == 2 * sizeof(std::int32_t));

std::string object_path(const H5::H5Object& object, const std::string& name)
{
  const std::string base = object.getObjName();
  return base == "/" ? "/" + name : base + "/" + name;
}
} // namespace

H5::DataSet write_array(H5::Group& group,
                        const std::string& name,
                        const H5::DataType& file_type,
                        const H5::DataType& memory_type,
                        const void* data,
                        hsize_t rows,
                        hsize_t cols,
                        const std::string& unit,
                        Compression compression)
{
  const int rank = cols == 0 ? 1 : 2;
  const hsize_t dims[2] = { rows, cols };
  const hsize_t width = std::max<hsize_t>(cols, 1);
  H5::DSetCreatPropList properties;
  if (compression == Compression::Large && rows * width >= compress_min_elements)
  {
    const hsize_t chunk[2] = { std::min(rows, chunk_elements / width), cols };
    properties.setChunk(rank, chunk);
    properties.setShuffle(); // groups the mostly zero high bytes of the ids for deflate
    properties.setDeflate(deflate_level);
  }
  H5::DataSet dataset = group.createDataSet(name, file_type, H5::DataSpace(rank, dims), properties);
  if (rows > 0)
    dataset.write(data, memory_type);
  write_text_attr(dataset, "unit", unit);
  return dataset;
}

H5::DataSet write_real_array(H5::Group& group,
                             const std::string& name,
                             const std::vector<double>& values,
                             const std::string& unit)
{
  return write_array(group,
                     name,
                     H5::PredType::IEEE_F64LE,
                     H5::PredType::NATIVE_DOUBLE,
                     values.data(),
                     values.size(),
                     0,
                     unit);
}

H5::DataSet write_int_array(H5::Group& group,
                            const std::string& name,
                            const std::vector<std::int64_t>& values,
                            const std::string& unit)
{
  return write_array(group,
                     name,
                     H5::PredType::STD_I64LE,
                     H5::PredType::NATIVE_INT64,
                     values.data(),
                     values.size(),
                     0,
                     unit);
}

void write_vec3_array(H5::Group& group,
                      const std::string& name,
                      const std::vector<Vec3>& values,
                      const std::string& unit)
{
  write_array(group,
              name,
              H5::PredType::IEEE_F64LE,
              H5::PredType::NATIVE_DOUBLE,
              values.empty() ? nullptr : values.front().data(),
              values.size(),
              3,
              unit);
}

void write_pair_array(H5::Group& group,
                      const std::string& name,
                      const std::vector<std::array<std::int32_t, 2>>& values)
{
  write_array(group,
              name,
              H5::PredType::STD_I32LE,
              H5::PredType::NATIVE_INT32,
              values.data(),
              values.size(),
              2,
              "-",
              Compression::Large);
}

H5::Group open_group(const H5::Group& parent, const std::string& name)
{
  if (!parent.nameExists(name) || parent.childObjType(name) != H5O_TYPE_GROUP)
    throw FileProblem(fmt::format("missing group {}", object_path(parent, name)));
  return parent.openGroup(name);
}

std::pair<H5::DataSet, hsize_t> open_array(const H5::Group& group,
                                           const std::string& name,
                                           hsize_t cols)
{
  if (!group.nameExists(name) || group.childObjType(name) != H5O_TYPE_DATASET)
    throw FileProblem(fmt::format("missing dataset {}", object_path(group, name)));
  H5::DataSet dataset = group.openDataSet(name);
  const H5T_class_t type_class = dataset.getTypeClass();
  if (type_class != H5T_FLOAT && type_class != H5T_INTEGER)
    throw FileProblem(fmt::format("dataset {} is not numeric", object_path(group, name)));
  const H5::DataSpace space = dataset.getSpace();
  if (space.getSimpleExtentType() == H5S_NULL) // another writer's way of storing "empty"
    return { dataset, 0 };
  const int rank = space.getSimpleExtentNdims();
  hsize_t dims[2] = { 0, 0 };
  if (rank == (cols == 0 ? 1 : 2))
    space.getSimpleExtentDims(dims);
  if (rank != (cols == 0 ? 1 : 2) || dims[1] != cols)
    throw FileProblem(
      fmt::format("dataset {} is not {}",
                  object_path(group, name),
                  cols == 0 ? std::string("1-D") : fmt::format("an n x {} array", cols)));
  return { dataset, dims[0] };
}

std::vector<double> read_real_array(const H5::Group& group, const std::string& name)
{
  return read_rows<double>(group, name, 0, H5::PredType::NATIVE_DOUBLE);
}

std::vector<Vec3> read_vec3_array(const H5::Group& group, const std::string& name)
{
  return read_rows<Vec3>(group, name, 3, H5::PredType::NATIVE_DOUBLE);
}

std::vector<std::array<std::int32_t, 2>> read_pair_array(const H5::Group& group,
                                                         const std::string& name)
{
  return read_rows<std::array<std::int32_t, 2>>(group, name, 2, H5::PredType::NATIVE_INT32);
}
} // namespace shearbox::hdf5
