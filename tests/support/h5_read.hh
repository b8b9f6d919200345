// Small readers of HDF5 objects for the tests (the C++ API, no granflow code), so
// the session layout is checked independently of the writer.
#pragma once

#include <string>
#include <vector>

#include <H5Cpp.h>

namespace granflow::test {

/// Dimensions of a dataset.
std::vector<hsize_t> dims(const H5::DataSet& ds);
/// Maximum dimensions of a dataset (H5S_UNLIMITED where unlimited).
std::vector<hsize_t> max_dims(const H5::DataSet& ds);
/// Chunk dimensions (empty if not chunked).
std::vector<hsize_t> chunk_dims(const H5::DataSet& ds);
/// Whether the deflate filter is in the dataset's pipeline.
bool has_deflate(const H5::DataSet& ds);
/// All values of a dataset, converted to double.
std::vector<double> read_all(const H5::DataSet& ds);

/// Attribute readers; throw H5::Exception if missing.
std::string string_attr(const H5::H5Object& obj, const std::string& name);
int int_attr(const H5::H5Object& obj, const std::string& name);
std::vector<double> double_attr(const H5::H5Object& obj, const std::string& name);

}  // namespace granflow::test
