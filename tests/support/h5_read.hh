// Small readers of HDF5 objects for the tests (the C++ API, no granflow code), so
// the session layout is checked independently of the writer.
#pragma once

#include <cstring>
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

/// Rows of a compound table: one member, read by name (the reader's own type,
/// so the layout is checked independently of the writer's structs).
template <class T>
std::vector<T> member(const H5::DataSet& ds, const char* name, const H5::DataType& type) {
  const size_t n = dims(ds)[0];
  std::vector<T> out(n);
  if (n == 0) return out;
  H5::CompType t(sizeof(T));
  t.insertMember(name, 0, type);
  ds.read(out.data(), t);
  return out;
}

/// Rows of a fixed-length text member of `len` (<= 256) bytes of a compound table.
inline std::vector<std::string> text_member(const H5::DataSet& ds, const char* name, size_t len) {
  struct Text {
    char c[256];
  };
  auto raw = member<Text>(ds, name, H5::StrType(H5::PredType::C_S1, len));
  std::vector<std::string> out;
  for (const Text& t : raw) out.emplace_back(t.c, strnlen(t.c, len));
  return out;
}

}  // namespace granflow::test
