#include "support/h5_read.hh"

namespace granflow::test {

std::vector<hsize_t> dims(const H5::DataSet& ds) {
  H5::DataSpace s = ds.getSpace();
  std::vector<hsize_t> d(s.getSimpleExtentNdims());
  s.getSimpleExtentDims(d.data());
  return d;
}

std::vector<hsize_t> max_dims(const H5::DataSet& ds) {
  H5::DataSpace s = ds.getSpace();
  std::vector<hsize_t> d(s.getSimpleExtentNdims()), m(d.size());
  s.getSimpleExtentDims(d.data(), m.data());
  return m;
}

std::vector<hsize_t> chunk_dims(const H5::DataSet& ds) {
  H5::DSetCreatPropList p = ds.getCreatePlist();
  if (p.getLayout() != H5D_CHUNKED) return {};
  std::vector<hsize_t> c(dims(ds).size());
  p.getChunk(static_cast<int>(c.size()), c.data());
  return c;
}

bool has_deflate(const H5::DataSet& ds) {
  H5::DSetCreatPropList p = ds.getCreatePlist();
  for (int i = 0; i < p.getNfilters(); ++i) {
    unsigned flags = 0, conf = 0;
    size_t n = 0;
    char name[64];
    if (p.getFilter(i, flags, n, nullptr, sizeof name, name, conf) == H5Z_FILTER_DEFLATE) return true;
  }
  return false;
}

std::vector<double> read_all(const H5::DataSet& ds) {
  hsize_t n = 1;
  for (hsize_t d : dims(ds)) n *= d;
  std::vector<double> v(n);
  if (n) ds.read(v.data(), H5::PredType::NATIVE_DOUBLE);
  return v;
}

std::string string_attr(const H5::H5Object& obj, const std::string& name) {
  H5::Attribute a = obj.openAttribute(name);
  std::string s;
  a.read(a.getStrType(), s);
  return s;
}

int int_attr(const H5::H5Object& obj, const std::string& name) {
  int v = 0;
  obj.openAttribute(name).read(H5::PredType::NATIVE_INT, &v);
  return v;
}

std::vector<double> double_attr(const H5::H5Object& obj, const std::string& name) {
  H5::Attribute a = obj.openAttribute(name);
  std::vector<double> v(a.getSpace().getSimpleExtentNpoints());
  a.read(H5::PredType::NATIVE_DOUBLE, v.data());
  return v;
}

}  // namespace granflow::test
