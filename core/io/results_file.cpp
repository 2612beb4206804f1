#include "io/results_file.hpp"

#include "util/error.hpp"
#include "util/sync_to_disk.hpp"

#include <H5Cpp.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <initializer_list>
#include <iterator>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>

namespace shearbox
{
namespace
{
namespace fs = std::filesystem;

constexpr const char* format_name = "shearbox-results";
constexpr std::int64_t format_version = 1;

// Only the index pairs are compressed: shuffle + deflate 1 shrinks them to ~40 %, whereas the
// floating-point arrays shrink by only ~15 % for ~12x the write time (measured for 20 000
// particles x 5 snapshots: 0.06 s raw, 0.8 s all compressed; see docs/results_format.md).
// Small arrays stay contiguous, which also covers empty ones (0-row contiguous datasets are fine).
enum class Compression
{
  None,
  Large ///< chunked + shuffle + deflate when at least compress_min_elements
};
constexpr hsize_t compress_min_elements = 4096;
constexpr hsize_t chunk_elements = 65536; // 256-512 KiB chunks, within HDF5's 1 MiB chunk cache
constexpr int deflate_level = 1;

// Arrays of Vec3 and of index pairs go to and from HDF5 without copying, as rows of a 2-D array.
static_assert(sizeof(Vec3) == 3 * sizeof(double));
static_assert(sizeof(std::array<std::int32_t, 2>) == 2 * sizeof(std::int32_t));

/// A problem with the content of a file being read; read_results adds the file name.
class FileProblem : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

// ---------------------------------------------------------------------------------------------
// HDF5 errors. The library prints its error stack to stderr by default and the C++ exception only
// says which call failed ("H5Fopen failed"), so for the scope of each public function the printing
// handler is replaced by one that keeps the innermost reason ("truncated file: eof = ...").

thread_local std::string hdf5_reason; // the error stack is per thread in thread-safe builds

herr_t keep_innermost(unsigned depth, const H5E_error2_t* error, void* /*client*/)
{
  if (depth == 0 && error->desc != nullptr)
    hdf5_reason = error->desc;
  return 0;
}

herr_t record_error(hid_t stack, void* /*client*/)
{
  hdf5_reason.clear();
  H5Ewalk2(stack, H5E_WALK_UPWARD, keep_innermost, nullptr);
  return 0;
}

class QuietHdf5
{
public:
  QuietHdf5()
  {
    // Like H5::Exception::dontPrint(), but keeps the reason; the old handler is restored after.
    H5Eget_auto2(H5E_DEFAULT, &old_function_, &old_data_);
    H5Eset_auto2(H5E_DEFAULT, record_error, nullptr);
    hdf5_reason.clear();
  }
  ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, old_function_, old_data_); }
  QuietHdf5(const QuietHdf5&) = delete;
  QuietHdf5& operator=(const QuietHdf5&) = delete;

private:
  H5E_auto2_t old_function_ = nullptr;
  void* old_data_ = nullptr;
};

std::string describe(const H5::Exception& error)
{
  if (!hdf5_reason.empty())
    return hdf5_reason;
  return error.getFuncName() + ": " + error.getDetailMsg();
}

// ---------------------------------------------------------------------------------------------
// Types.

/// Fixed-length, NUL-padded UTF-8 of `length` bytes (at least 1, HDF5's minimum). Fixed rather
/// than variable length: variable-length strings live in the global heap, which has no checksum,
/// and HDF5 1.10 crashes on some corrupted global heaps instead of reporting an error.
H5::StrType text_type(std::size_t length)
{
  H5::StrType type(H5::PredType::C_S1, std::max<std::size_t>(length, 1));
  type.setStrpad(H5T_STR_NULLPAD);
  type.setCset(H5T_CSET_UTF8);
  return type;
}

/// The enum h5py uses for numpy bools, so Python readers get True/False.
H5::EnumType bool_type()
{
  H5::EnumType type(H5::PredType::NATIVE_INT8);
  std::int8_t no = 0; // non-const: insert() takes void* in HDF5 1.10
  std::int8_t yes = 1;
  type.insert("FALSE", &no);
  type.insert("TRUE", &yes);
  return type;
}

std::string object_path(const H5::H5Object& object, const std::string& name)
{
  const std::string base = object.getObjName();
  return base == "/" ? "/" + name : base + "/" + name;
}

// ---------------------------------------------------------------------------------------------
// Attributes.

H5::DataSpace scalar_space()
{
  return H5::DataSpace(H5S_SCALAR);
}

H5::DataSpace list_space(std::size_t size)
{
  const hsize_t dims[1] = { size };
  return H5::DataSpace(1, dims);
}

void write_real_attr(H5::H5Object& object, const std::string& name, double value)
{
  object.createAttribute(name, H5::PredType::IEEE_F64LE, scalar_space())
    .write(H5::PredType::NATIVE_DOUBLE, &value);
}

void write_int_attr(H5::H5Object& object, const std::string& name, std::int64_t value)
{
  object.createAttribute(name, H5::PredType::STD_I64LE, scalar_space())
    .write(H5::PredType::NATIVE_INT64, &value);
}

void write_bool_attr(H5::H5Object& object, const std::string& name, bool value)
{
  const std::int8_t stored = value ? 1 : 0;
  object.createAttribute(name, bool_type(), scalar_space()).write(bool_type(), &stored);
}

void write_text_attr(H5::H5Object& object, const std::string& name, const std::string& value)
{
  const H5::StrType type = text_type(value.size());
  object.createAttribute(name, type, scalar_space()).write(type, value);
}

void write_real_list_attr(H5::H5Object& object,
                          const std::string& name,
                          const std::vector<double>& values)
{
  H5::Attribute attribute =
    object.createAttribute(name, H5::PredType::IEEE_F64LE, list_space(values.size()));
  if (!values.empty()) // H5Awrite rejects the null pointer of an empty vector
    attribute.write(H5::PredType::NATIVE_DOUBLE, values.data());
}

void write_text_list_attr(H5::H5Object& object,
                          const std::string& name,
                          const std::vector<std::string>& values)
{
  std::size_t width = 0;
  for (const auto& value : values)
    width = std::max(width, value.size());
  const H5::StrType type = text_type(width);
  std::string buffer(values.size() * type.getSize(), '\0');
  for (std::size_t i = 0; i < values.size(); ++i)
    buffer.replace(i * type.getSize(), values[i].size(), values[i]);
  H5::Attribute attribute = object.createAttribute(name, type, list_space(values.size()));
  if (!values.empty())
    attribute.write(type, buffer.data());
}

H5::Attribute open_attr(const H5::H5Object& object, const std::string& name)
{
  if (!object.attrExists(name))
    throw FileProblem(fmt::format("missing attribute '{}' of {}", name, object.getObjName()));
  return object.openAttribute(name);
}

/// Element count of an attribute that must hold one value or a list; a null dataspace is empty.
hsize_t attr_elements(const H5::Attribute& attribute)
{
  const H5::DataSpace space = attribute.getSpace();
  if (space.getSimpleExtentType() == H5S_NULL)
    return 0;
  if (space.getSimpleExtentNdims() > 1)
    throw FileProblem(
      fmt::format("attribute '{}' is not a single value or a list", attribute.getName()));
  return static_cast<hsize_t>(space.getSimpleExtentNpoints());
}

H5::Attribute open_scalar_attr(const H5::H5Object& object,
                               const std::string& name,
                               std::initializer_list<H5T_class_t> classes,
                               const char* expected)
{
  H5::Attribute attribute = open_attr(object, name);
  const H5T_class_t type_class = attribute.getTypeClass();
  if (std::find(classes.begin(), classes.end(), type_class) == classes.end() ||
      attr_elements(attribute) != 1)
    throw FileProblem(
      fmt::format("attribute '{}' of {} is not {}", name, object.getObjName(), expected));
  return attribute;
}

double read_real_attr(const H5::H5Object& object, const std::string& name)
{
  double value = 0.0;
  open_scalar_attr(object, name, { H5T_FLOAT, H5T_INTEGER }, "a number")
    .read(H5::PredType::NATIVE_DOUBLE, &value);
  return value;
}

std::int64_t read_int_attr(const H5::H5Object& object, const std::string& name)
{
  std::int64_t value = 0;
  open_scalar_attr(object, name, { H5T_INTEGER }, "an integer")
    .read(H5::PredType::NATIVE_INT64, &value);
  return value;
}

bool read_bool_attr(const H5::H5Object& object, const std::string& name)
{
  const H5::Attribute attribute =
    open_scalar_attr(object, name, { H5T_ENUM, H5T_INTEGER }, "a boolean");
  if (attribute.getTypeClass() == H5T_ENUM)
  {
    std::int8_t value = 0; // converted by member name, so any FALSE/TRUE enum works
    attribute.read(bool_type(), &value);
    return value != 0;
  }
  std::int64_t value = 0;
  attribute.read(H5::PredType::NATIVE_INT64, &value);
  return value != 0;
}

std::string read_text_attr(const H5::H5Object& object, const std::string& name)
{
  const H5::Attribute attribute = open_scalar_attr(object, name, { H5T_STRING }, "a string");
  std::string value;
  attribute.read(attribute.getStrType(), value); // handles fixed and variable length
  return value;
}

std::vector<double> read_real_list_attr(const H5::H5Object& object, const std::string& name)
{
  const H5::Attribute attribute = open_attr(object, name);
  const H5T_class_t type_class = attribute.getTypeClass();
  if (type_class != H5T_FLOAT && type_class != H5T_INTEGER)
    throw FileProblem(
      fmt::format("attribute '{}' of {} is not a list of numbers", name, object.getObjName()));
  std::vector<double> values(attr_elements(attribute));
  if (!values.empty())
    attribute.read(H5::PredType::NATIVE_DOUBLE, values.data());
  return values;
}

std::vector<std::string> read_text_list_attr(const H5::H5Object& object, const std::string& name)
{
  const H5::Attribute attribute = open_attr(object, name);
  if (attribute.getTypeClass() != H5T_STRING)
    throw FileProblem(
      fmt::format("attribute '{}' of {} is not a list of strings", name, object.getObjName()));
  const hsize_t count = attr_elements(attribute);
  std::vector<std::string> values;
  if (count == 0)
    return values;
  const H5::StrType type = attribute.getStrType();
  if (type.isVariableStr()) // as h5py writes str lists
  {
    std::vector<char*> pointers(count, nullptr);
    attribute.read(type, pointers.data());
    for (char* pointer : pointers)
      values.emplace_back(pointer != nullptr ? pointer : "");
    H5::DataSet::vlenReclaim(pointers.data(), type, attribute.getSpace());
  }
  else // fixed length, as written by shearbox
  {
    const std::size_t size = type.getSize();
    std::vector<char> buffer(count * size);
    attribute.read(type, buffer.data());
    for (std::size_t i = 0; i < count; ++i)
    {
      std::string value(buffer.data() + i * size, strnlen(buffer.data() + i * size, size));
      if (type.getStrpad() == H5T_STR_SPACEPAD)
        value.erase(value.find_last_not_of(' ') + 1);
      values.push_back(std::move(value));
    }
  }
  return values;
}

// ---------------------------------------------------------------------------------------------
// Arrays: `rows` x `cols` datasets, 1-D when cols == 0.

H5::DataSet write_array(H5::Group& group,
                        const std::string& name,
                        const H5::DataType& file_type,
                        const H5::DataType& memory_type,
                        const void* data,
                        hsize_t rows,
                        hsize_t cols,
                        const std::string& unit,
                        Compression compression = Compression::None)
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

/// Opens a numeric dataset of `cols` columns (1-D for cols == 0) and returns it with its row count.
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

// ---------------------------------------------------------------------------------------------
// Consistency rules shared by the writer and the reader, so that whatever is written reads back.

std::string snapshot_problem(const Snapshot& snapshot)
{
  // The first array of each group sets the count the others must match.
  const auto rows =
    [](const char* name, std::size_t actual, const char* reference, std::size_t expected)
  {
    return actual == expected
             ? std::string()
             : fmt::format("{} has {} rows but {} has {}", name, actual, reference, expected);
  };
  const std::size_t particles = snapshot.radius.size();
  const std::size_t contacts = snapshot.contact_pair.size();
  const std::size_t wall_contacts = snapshot.wall_contact.size();
  const char* radius = "particles/radius";
  const char* pair = "contacts/pair";
  for (const std::string& problem :
       { rows("particles/position", snapshot.position.size(), radius, particles),
         rows("particles/velocity", snapshot.velocity.size(), radius, particles),
         rows("particles/spin", snapshot.spin.size(), radius, particles),
         rows("particles/displacement", snapshot.displacement.size(), radius, particles),
         rows("contacts/point", snapshot.contact_point.size(), pair, contacts),
         rows("contacts/normal", snapshot.contact_normal.size(), pair, contacts),
         rows("contacts/normal_force", snapshot.normal_force.size(), pair, contacts),
         rows("contacts/shear_force", snapshot.shear_force.size(), pair, contacts),
         rows("contacts/rolling_moment", snapshot.rolling_moment.size(), pair, contacts),
         rows("wall_contacts/normal_force",
              snapshot.wall_normal_force.size(),
              "wall_contacts/pair",
              wall_contacts) })
    if (!problem.empty())
      return problem;

  // Ids are checked too: the figures index the particle arrays with them.
  const auto in_range = [](std::int32_t id, std::size_t count)
  { return id >= 0 && static_cast<std::size_t>(id) < count; };
  for (std::size_t c = 0; c < contacts; ++c)
    for (std::int32_t id : snapshot.contact_pair[c])
      if (!in_range(id, particles))
        return fmt::format("contact {} refers to particle {} of {}", c, id, particles);
  for (std::size_t c = 0; c < wall_contacts; ++c)
  {
    const auto [particle, wall] = snapshot.wall_contact[c];
    if (!in_range(particle, particles) || !in_range(wall, snapshot.walls.size()))
      return fmt::format("wall contact {} refers to particle {} of {} and wall {} of {}",
                         c,
                         particle,
                         particles,
                         wall,
                         snapshot.walls.size());
  }
  return {};
}

std::string curve_problem(const std::vector<CurvePoint>& curve)
{
  for (std::size_t i = 0; i < curve.size(); ++i)
    if (curve[i].stage < 0 || static_cast<std::size_t>(curve[i].stage) >= stage_names().size())
      return fmt::format("curve point {} has stage index {}, not 0 to {}",
                         i,
                         curve[i].stage,
                         stage_names().size() - 1);
  return {};
}

// ---------------------------------------------------------------------------------------------
// Run info, described once for writing and reading.

using RunField = std::variant<std::string RunInfo::*, std::int64_t RunInfo::*, double RunInfo::*>;

struct RunAttribute
{
  const char* name;
  const char* unit;
  RunField field;
};

const std::array<RunAttribute, 12>& run_attributes()
{
  static const std::array<RunAttribute, 12> attributes = { {
    { "shearbox_version", "-", &RunInfo::shearbox_version },
    { "status", "-", &RunInfo::status },
    { "created", "-", &RunInfo::created },
    { "particle_count", "-", &RunInfo::particle_count },
    { "time_step", "s", &RunInfo::time_step },
    { "critical_time_step", "s", &RunInfo::critical_time_step },
    { "density_scale", "-", &RunInfo::density_scale },
    { "threads", "-", &RunInfo::threads },
    { "wall_seconds", "s", &RunInfo::wall_seconds },
    { "steps", "-", &RunInfo::steps },
    { "specimen_height", "m", &RunInfo::specimen_height },
    { "solid_volume", "m^3", &RunInfo::solid_volume },
  } };
  return attributes;
}

// ---------------------------------------------------------------------------------------------
// Writing.

std::string snapshot_name(std::size_t index)
{
  return fmt::format("{:04d}", index);
}

bool is_integer_column(std::string_view name)
{
  return name == "step" || name == "stage";
}

void write_parameters(H5::H5File& file, const Parameters& parameters)
{
  H5::Group values = file.createGroup("parameters");
  H5::Group units = file.createGroup("parameters_units");
  for (const auto& [key, value] : parameters.values())
  {
    std::visit(
      [&, &name = key](const auto& v)
      {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>)
          write_real_attr(values, name, v);
        else if constexpr (std::is_same_v<T, std::int64_t>)
          write_int_attr(values, name, v);
        else if constexpr (std::is_same_v<T, bool>)
          write_bool_attr(values, name, v);
        else if constexpr (std::is_same_v<T, std::string>)
          write_text_attr(values, name, v);
        else
          write_real_list_attr(values, name, v);
      },
      value);
    const ParameterSpec* spec = find_parameter(key);
    write_text_attr(units, key, spec != nullptr ? spec->unit : "");
  }
}

void write_run_info(H5::H5File& file, const RunInfo& info)
{
  H5::Group run = file.createGroup("run");
  H5::Group units = file.createGroup("run_units");
  for (const RunAttribute& attribute : run_attributes())
  {
    std::visit(
      [&](auto member)
      {
        const auto& value = info.*member;
        using T = std::decay_t<decltype(value)>;
        if constexpr (std::is_same_v<T, std::string>)
          write_text_attr(run, attribute.name, value);
        else if constexpr (std::is_same_v<T, std::int64_t>)
          write_int_attr(run, attribute.name, value);
        else
          write_real_attr(run, attribute.name, value);
      },
      attribute.field);
    write_text_attr(units, attribute.name, attribute.unit);
  }
}

void write_series(H5::H5File& file, const std::vector<CurvePoint>& curve)
{
  H5::Group series = file.createGroup("series");
  write_text_list_attr(series, "stage_names", stage_names());
  const auto& columns = curve_columns();
  for (std::size_t c = 0; c < columns.size(); ++c)
  {
    std::vector<double> values;
    values.reserve(curve.size());
    for (const CurvePoint& point : curve)
      values.push_back(curve_column(point, c));
    H5::DataSet dataset;
    if (is_integer_column(columns[c].name))
    {
      std::vector<std::int64_t> integers;
      std::transform(values.begin(),
                     values.end(),
                     std::back_inserter(integers),
                     [](double v) { return std::llround(v); });
      dataset = write_int_array(series, columns[c].name, integers, columns[c].unit);
    }
    else
      dataset = write_real_array(series, columns[c].name, values, columns[c].unit);
    write_text_attr(dataset, "doc", columns[c].doc);
  }
}

void write_snapshot(H5::Group& parent, const std::string& name, const Snapshot& snapshot)
{
  H5::Group group = parent.createGroup(name);
  write_text_attr(group, "stage", snapshot.stage);
  write_int_attr(group, "step", snapshot.step);
  write_real_attr(group, "time", snapshot.time);
  write_real_attr(group, "shear_displacement", snapshot.shear_displacement);

  H5::Group particles = group.createGroup("particles");
  write_vec3_array(particles, "position", snapshot.position, "m");
  write_real_array(particles, "radius", snapshot.radius, "m");
  write_vec3_array(particles, "velocity", snapshot.velocity, "m/s");
  write_vec3_array(particles, "spin", snapshot.spin, "rad/s");
  write_vec3_array(particles, "displacement", snapshot.displacement, "m");

  H5::Group contacts = group.createGroup("contacts");
  write_pair_array(contacts, "pair", snapshot.contact_pair);
  write_vec3_array(contacts, "point", snapshot.contact_point, "m");
  write_vec3_array(contacts, "normal", snapshot.contact_normal, "-");
  write_real_array(contacts, "normal_force", snapshot.normal_force, "N");
  write_vec3_array(contacts, "shear_force", snapshot.shear_force, "N");
  write_vec3_array(contacts, "rolling_moment", snapshot.rolling_moment, "N m");

  H5::Group wall_contacts = group.createGroup("wall_contacts");
  write_pair_array(wall_contacts, "pair", snapshot.wall_contact);
  write_real_array(wall_contacts, "normal_force", snapshot.wall_normal_force, "N");

  H5::Group walls = group.createGroup("walls");
  std::vector<std::string> names;
  std::vector<Vec3> origin, edge_u, edge_v;
  for (const WallGeometry& wall : snapshot.walls)
  {
    names.push_back(wall.name);
    origin.push_back(wall.origin);
    edge_u.push_back(wall.edge_u);
    edge_v.push_back(wall.edge_v);
  }
  write_text_list_attr(walls, "names", names);
  write_vec3_array(walls, "origin", origin, "m");
  write_vec3_array(walls, "edge_u", edge_u, "m");
  write_vec3_array(walls, "edge_v", edge_v, "m");
}

void write_hdf5(const fs::path& file_path, const RunResult& result)
{
  // The 1.8 file format checksums its metadata (object headers, superblock), so most damage is
  // reported as an error rather than read as garbage; readable by HDF5 1.8 and later.
  H5::FileAccPropList access;
  access.setLibverBounds(H5F_LIBVER_V18, H5F_LIBVER_V18);
  H5::H5File file(file_path.string(), H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, access);
  write_text_attr(file, "format", format_name);
  write_int_attr(file, "format_version", format_version);
  write_parameters(file, result.parameters);
  write_run_info(file, result.info);
  write_series(file, result.curve);
  H5::Group snapshots = file.createGroup("snapshots");
  for (std::size_t i = 0; i < result.snapshots.size(); ++i)
    write_snapshot(snapshots, snapshot_name(i), result.snapshots[i]);
  file.close();
}

/// Refuses, before anything is written, a target that is a directory, exists without `overwrite`
/// or lies in a missing directory.
void check_target(const fs::path& path, bool overwrite)
{
  std::error_code ignored;
  const fs::file_status status = fs::symlink_status(path, ignored);
  if (fs::is_directory(status))
    throw ResultsFileError(fmt::format("{} is a directory, not a results file", path.string()));
  if (fs::exists(status) && !overwrite)
    throw ResultsFileError(
      fmt::format("{} already exists; pass --overwrite to replace it", path.string()));
  const fs::path directory = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (!fs::is_directory(directory, ignored))
    throw ResultsFileError(fmt::format(
      "cannot write {}: directory {} does not exist", path.string(), directory.string()));
}

/// Runs `write_temp` on `<path>.partial-<pid>` and renames the result onto `path`. Whatever fails,
/// the temporary file is removed.
void write_atomically(const fs::path& path,
                      bool overwrite,
                      const std::function<void(const fs::path&)>& write_temp)
{
  check_target(path, overwrite);
  std::error_code ignored;
  fs::path temp = path;
  temp += ".partial-" + std::to_string(::getpid());
  const auto fail = [&](const std::string& reason)
  {
    fs::remove(temp, ignored);
    return ResultsFileError(fmt::format("cannot write {}: {}", path.string(), reason));
  };
  try
  {
    write_temp(temp);
    sync_to_disk(temp);
    fs::rename(temp, path);
  }
  catch (const H5::Exception& error)
  {
    throw fail(describe(error));
  }
  catch (const fs::filesystem_error& error)
  {
    throw fail(error.code().message());
  }
  catch (const std::exception& error)
  {
    throw fail(error.what());
  }
}

// ---------------------------------------------------------------------------------------------
// Reading.

ParameterValue read_parameter(const H5::Group& group, const ParameterSpec& spec)
{
  switch (spec.type)
  {
    case ParameterType::Real:
      return read_real_attr(group, spec.key);
    case ParameterType::Integer:
      return read_int_attr(group, spec.key);
    case ParameterType::Boolean:
      return read_bool_attr(group, spec.key);
    case ParameterType::Text:
      return read_text_attr(group, spec.key);
    case ParameterType::RealList:
      return read_real_list_attr(group, spec.key);
  }
  throw FileProblem("parameter " + spec.key + " has an unknown type");
}

/// Known keys are set (and validated) one by one; unknown keys, e.g. from a newer shearbox, are
/// skipped and missing keys keep their defaults.
Parameters read_parameters(const H5::Group& root)
{
  const H5::Group group = open_group(root, "parameters");
  Parameters parameters;
  const int count = group.getNumAttrs();
  for (int i = 0; i < count; ++i)
  {
    const std::string key = group.openAttribute(static_cast<unsigned>(i)).getName();
    const ParameterSpec* spec = find_parameter(key);
    if (spec == nullptr)
      continue;
    try
    {
      parameters.set(key, read_parameter(group, *spec));
    }
    catch (const ConfigError& error)
    {
      throw FileProblem(fmt::format("parameter {}: {}", key, error.what()));
    }
  }
  return parameters;
}

RunInfo read_run_info(const H5::Group& root)
{
  const H5::Group run = open_group(root, "run");
  RunInfo info;
  for (const RunAttribute& attribute : run_attributes())
  {
    std::visit(
      [&](auto member)
      {
        auto& value = info.*member;
        using T = std::decay_t<decltype(value)>;
        if constexpr (std::is_same_v<T, std::string>)
          value = read_text_attr(run, attribute.name);
        else if constexpr (std::is_same_v<T, std::int64_t>)
          value = read_int_attr(run, attribute.name);
        else
          value = read_real_attr(run, attribute.name);
      },
      attribute.field);
  }
  return info;
}

std::vector<CurvePoint> read_series(const H5::Group& root)
{
  const H5::Group series = open_group(root, "series");

  // Stage indices are translated through the names stored in the file, so a file stays readable
  // if stages are ever added or reordered.
  std::vector<double> stage_map;
  for (const std::string& name : read_text_list_attr(series, "stage_names"))
  {
    const auto& ours = stage_names();
    const auto found = std::find(ours.begin(), ours.end(), name);
    if (found == ours.end())
      throw FileProblem(fmt::format("unknown stage '{}' in /series stage_names", name));
    stage_map.push_back(static_cast<double>(found - ours.begin()));
  }

  const auto& columns = curve_columns();
  std::vector<CurvePoint> curve;
  for (std::size_t c = 0; c < columns.size(); ++c)
  {
    const std::vector<double> values = read_real_array(series, columns[c].name);
    if (c == 0)
      curve.resize(values.size());
    else if (values.size() != curve.size())
      throw FileProblem(fmt::format("/series/{} has {} values but /series/{} has {}",
                                    columns[c].name,
                                    values.size(),
                                    columns[0].name,
                                    curve.size()));
    const bool is_stage = std::string_view(columns[c].name) == "stage";
    for (std::size_t i = 0; i < values.size(); ++i)
    {
      double value = values[i];
      if (is_stage)
      {
        const double index = value;
        if (!(index >= 0 && index < static_cast<double>(stage_map.size())))
          throw FileProblem(fmt::format("/series/stage[{}] = {} is not an index into "
                                        "stage_names",
                                        i,
                                        value));
        value = stage_map[static_cast<std::size_t>(index)];
      }
      set_curve_column(curve[i], c, value);
    }
  }
  return curve;
}

std::vector<WallGeometry> read_walls(const H5::Group& snapshot)
{
  const H5::Group walls = open_group(snapshot, "walls");
  const std::vector<std::string> names = read_text_list_attr(walls, "names");
  const std::vector<Vec3> origin = read_vec3_array(walls, "origin");
  const std::vector<Vec3> edge_u = read_vec3_array(walls, "edge_u");
  const std::vector<Vec3> edge_v = read_vec3_array(walls, "edge_v");
  if (origin.size() != names.size() || edge_u.size() != names.size() ||
      edge_v.size() != names.size())
    throw FileProblem(fmt::format("{}: {} wall names but {}, {}, {} rows of origin, edge_u, edge_v",
                                  walls.getObjName(),
                                  names.size(),
                                  origin.size(),
                                  edge_u.size(),
                                  edge_v.size()));
  std::vector<WallGeometry> result(names.size());
  for (std::size_t w = 0; w < names.size(); ++w)
    result[w] = WallGeometry{ names[w], origin[w], edge_u[w], edge_v[w] };
  return result;
}

Snapshot read_snapshot(const H5::Group& group)
{
  Snapshot snapshot;
  snapshot.stage = read_text_attr(group, "stage");
  snapshot.step = read_int_attr(group, "step");
  snapshot.time = read_real_attr(group, "time");
  snapshot.shear_displacement = read_real_attr(group, "shear_displacement");

  const H5::Group particles = open_group(group, "particles");
  snapshot.position = read_vec3_array(particles, "position");
  snapshot.radius = read_real_array(particles, "radius");
  snapshot.velocity = read_vec3_array(particles, "velocity");
  snapshot.spin = read_vec3_array(particles, "spin");
  snapshot.displacement = read_vec3_array(particles, "displacement");

  const H5::Group contacts = open_group(group, "contacts");
  snapshot.contact_pair = read_pair_array(contacts, "pair");
  snapshot.contact_point = read_vec3_array(contacts, "point");
  snapshot.contact_normal = read_vec3_array(contacts, "normal");
  snapshot.normal_force = read_real_array(contacts, "normal_force");
  snapshot.shear_force = read_vec3_array(contacts, "shear_force");
  snapshot.rolling_moment = read_vec3_array(contacts, "rolling_moment");

  const H5::Group wall_contacts = open_group(group, "wall_contacts");
  snapshot.wall_contact = read_pair_array(wall_contacts, "pair");
  snapshot.wall_normal_force = read_real_array(wall_contacts, "normal_force");

  snapshot.walls = read_walls(group);

  if (const std::string problem = snapshot_problem(snapshot); !problem.empty())
    throw FileProblem(fmt::format("{}: {}", group.getObjName(), problem));
  return snapshot;
}

std::vector<Snapshot> read_snapshots(const H5::Group& root)
{
  const H5::Group group = open_group(root, "snapshots");
  std::vector<Snapshot> snapshots;
  const hsize_t count = group.getNumObjs();
  for (std::size_t i = 0; i < count; ++i)
    snapshots.push_back(read_snapshot(open_group(group, snapshot_name(i))));
  return snapshots;
}

RunResult read_hdf5(const H5::H5File& file)
{
  if (!file.attrExists("format"))
    throw FileProblem("not a shearbox results file (no 'format' attribute on the root group)");
  const std::string format = read_text_attr(file, "format");
  if (format != format_name)
    throw FileProblem(fmt::format("not a shearbox results file (format is '{}')", format));
  const std::int64_t version = read_int_attr(file, "format_version");
  if (version < 1 || version > format_version)
    throw FileProblem(fmt::format("format_version {} is not supported; this shearbox reads "
                                  "version {} (a newer shearbox may have written the file)",
                                  version,
                                  format_version));
  RunResult result;
  result.parameters = read_parameters(file);
  result.info = read_run_info(file);
  result.curve = read_series(file);
  result.snapshots = read_snapshots(file);
  return result;
}

// ---------------------------------------------------------------------------------------------
// CSV.

void write_text_file(const fs::path& file_path, const std::string& text)
{
  std::FILE* file = std::fopen(file_path.c_str(), "wb");
  if (file == nullptr)
    throw std::runtime_error(std::strerror(errno));
  const bool written = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  const int write_errno = errno;
  if (std::fclose(file) != 0 || !written)
    throw std::runtime_error(std::strerror(written ? errno : write_errno));
}
} // namespace

void write_results(const std::filesystem::path& path, const RunResult& result, bool overwrite)
{
  const QuietHdf5 quiet;
  check_target(path, overwrite);
  // A result that could not be read back is refused before anything is written.
  std::string problem = curve_problem(result.curve);
  for (std::size_t i = 0; i < result.snapshots.size() && problem.empty(); ++i)
    if (const std::string p = snapshot_problem(result.snapshots[i]); !p.empty())
      problem = fmt::format("snapshot {}: {}", i, p);
  if (!problem.empty())
    throw ResultsFileError(fmt::format("cannot write {}: {}", path.string(), problem));
  write_atomically(path, overwrite, [&](const fs::path& temp) { write_hdf5(temp, result); });
}

RunResult read_results(const std::filesystem::path& path)
{
  const QuietHdf5 quiet;
  const std::string name = path.string();
  std::error_code ignored;
  const fs::file_status status = fs::status(path, ignored);
  if (!fs::exists(status))
    throw ResultsFileError(fmt::format("{}: no such file", name));
  if (fs::is_directory(status))
    throw ResultsFileError(fmt::format("{} is a directory, not a results file", name));
  try
  {
    if (!H5::H5File::isHdf5(name))
      throw FileProblem("not an HDF5 file (shearbox results files are HDF5)");
    H5::H5File file;
    try
    {
      file.openFile(name, H5F_ACC_RDONLY);
    }
    catch (const H5::Exception& error)
    {
      throw FileProblem("damaged or truncated HDF5 file (" + describe(error) + ")");
    }
    return read_hdf5(file);
  }
  catch (const FileProblem& error)
  {
    throw ResultsFileError(fmt::format("{}: {}", name, error.what()));
  }
  catch (const H5::Exception& error)
  {
    throw ResultsFileError(
      fmt::format("{}: cannot read the HDF5 file ({})", name, describe(error)));
  }
  catch (const std::bad_alloc&) // sizes in a damaged file can be absurd
  {
    throw ResultsFileError(fmt::format("{}: damaged file (an array is too large to read)", name));
  }
}

void write_curves_csv(const std::filesystem::path& path,
                      const std::vector<CurvePoint>& curve,
                      bool overwrite)
{
  const auto& stages = stage_names();
  const auto shear =
    static_cast<std::size_t>(std::find(stages.begin(), stages.end(), "shear") - stages.begin());
  std::string text = "shear_displacement_mm,shear_stress_kPa,normal_stress_kPa,"
                     "vertical_displacement_mm,shear_strain,volumetric_strain,porosity,"
                     "coordination_number,unbalanced_ratio,kinetic_energy_J,time_s,step,stage\n";
  auto out = std::back_inserter(text);
  // 15 significant digits: all a double reliably carries, without the last-bit noise of the unit
  // conversion (0.3 mm, not 0.30000000000000004). Exact values are in the HDF5 file.
  for (const CurvePoint& p : curve)
  {
    if (p.stage < 0 || static_cast<std::size_t>(p.stage) != shear)
      continue;
    fmt::format_to(out,
                   "{:.15g},{:.15g},{:.15g},{:.15g},",
                   p.shear_displacement * 1e3,
                   p.shear_stress / 1e3,
                   p.normal_stress / 1e3,
                   p.vertical_displacement * 1e3);
    fmt::format_to(out,
                   "{:.15g},{:.15g},{:.15g},{:.15g},{:.15g},{:.15g},{:.15g},{},{}\n",
                   p.shear_strain,
                   p.volumetric_strain,
                   p.porosity,
                   p.coordination_number,
                   p.unbalanced_ratio,
                   p.kinetic_energy,
                   p.time,
                   p.step,
                   stages[shear]);
  }
  write_atomically(path, overwrite, [&](const fs::path& temp) { write_text_file(temp, text); });
}
} // namespace shearbox
