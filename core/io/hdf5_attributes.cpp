#include "io/hdf5_attributes.hpp"

#include "io/hdf5_errors.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <initializer_list>
#include <utility>

namespace shearbox::hdf5
{
namespace
{
H5::DataSpace scalar_space()
{
  return H5::DataSpace(H5S_SCALAR);
}

H5::DataSpace list_space(std::size_t size)
{
  const hsize_t dims[1] = { size };
  return H5::DataSpace(1, dims);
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
} // namespace

// Fixed rather than variable length: variable-length strings live in the global heap, which has no
// checksum, and HDF5 1.10 crashes on some corrupted global heaps instead of reporting an error.
H5::StrType text_type(std::size_t length)
{
  H5::StrType type(H5::PredType::C_S1, std::max<std::size_t>(length, 1));
  type.setStrpad(H5T_STR_NULLPAD);
  type.setCset(H5T_CSET_UTF8);
  return type;
}

H5::EnumType bool_type()
{
  H5::EnumType type(H5::PredType::NATIVE_INT8);
  std::int8_t no = 0; // non-const: insert() takes void* in HDF5 1.10
  std::int8_t yes = 1;
  type.insert("FALSE", &no);
  type.insert("TRUE", &yes);
  return type;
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
} // namespace shearbox::hdf5
