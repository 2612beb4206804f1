#pragma once
// Single values and lists stored as HDF5 attributes, in the types every shearbox file uses:
// little-endian f64 and i64, fixed-length UTF-8 text, h5py's boolean enum. Readers accept what
// other writers (h5py) store for the same value and throw FileProblem naming the attribute.
// Call inside a QuietHdf5 scope.
#include <H5Cpp.h>

#include <cstdint>
#include <string>
#include <vector>

namespace shearbox::hdf5
{
/// Fixed-length, NUL-padded UTF-8 of `length` bytes (at least 1, HDF5's minimum).
H5::StrType text_type(std::size_t length);

/// The enum h5py uses for numpy bools, so Python readers get True/False.
H5::EnumType bool_type();

void write_real_attr(H5::H5Object& object, const std::string& name, double value);
void write_int_attr(H5::H5Object& object, const std::string& name, std::int64_t value);
void write_bool_attr(H5::H5Object& object, const std::string& name, bool value);
void write_text_attr(H5::H5Object& object, const std::string& name, const std::string& value);
void write_real_list_attr(H5::H5Object& object,
                          const std::string& name,
                          const std::vector<double>& values);
/// All strings padded to the longest one.
void write_text_list_attr(H5::H5Object& object,
                          const std::string& name,
                          const std::vector<std::string>& values);

/// Accepts integers too.
double read_real_attr(const H5::H5Object& object, const std::string& name);
std::int64_t read_int_attr(const H5::H5Object& object, const std::string& name);
/// Accepts any FALSE/TRUE enum and integers (non-zero is true).
bool read_bool_attr(const H5::H5Object& object, const std::string& name);
/// Fixed or variable length.
std::string read_text_attr(const H5::H5Object& object, const std::string& name);
/// Accepts integers and a null dataspace (empty).
std::vector<double> read_real_list_attr(const H5::H5Object& object, const std::string& name);
/// Fixed length (NUL- or space-padded) or variable length, as h5py writes lists of str.
std::vector<std::string> read_text_list_attr(const H5::H5Object& object, const std::string& name);
} // namespace shearbox::hdf5
