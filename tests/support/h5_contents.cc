#include "support/h5_contents.hh"

#include <hdf5.h>

#include <cstring>
#include <stdexcept>

namespace granflow::test {

namespace {

struct Visit {
  std::map<std::string, std::vector<unsigned char>>* out;
  const std::set<std::string>* skip;
  std::string object;  // path of the object whose attributes are being read
};

std::vector<unsigned char> string_bytes(hid_t type, hid_t space, bool attribute, hid_t id) {
  hid_t mem = H5Tcopy(H5T_C_S1);
  H5Tset_size(mem, H5T_VARIABLE);
  char* text = nullptr;
  std::vector<unsigned char> bytes;
  const herr_t rc = attribute ? H5Aread(id, mem, &text) : H5Dread(id, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, &text);
  if (rc >= 0 && text) bytes.assign(text, text + std::strlen(text));
  if (text) H5Dvlen_reclaim(mem, space, H5P_DEFAULT, &text);
  H5Tclose(mem);
  (void)type;
  return bytes;
}

herr_t on_attribute(hid_t object, const char* name, const H5A_info_t*, void* data) {
  auto* v = static_cast<Visit*>(data);
  if (v->skip->count(name)) return 0;
  hid_t attr = H5Aopen(object, name, H5P_DEFAULT);
  hid_t type = H5Aget_type(attr), space = H5Aget_space(attr);
  std::vector<unsigned char> bytes;
  if (H5Tis_variable_str(type) > 0) {
    bytes = string_bytes(type, space, true, attr);
  } else {
    bytes.resize(size_t(H5Sget_simple_extent_npoints(space)) * H5Tget_size(type));
    if (!bytes.empty()) H5Aread(attr, type, bytes.data());
  }
  (*v->out)[v->object + "@" + name] = bytes;
  H5Sclose(space);
  H5Tclose(type);
  H5Aclose(attr);
  return 0;
}

void read_attributes(hid_t object, const std::string& path, Visit& v) {
  v.object = path;
  hsize_t index = 0;
  H5Aiterate2(object, H5_INDEX_NAME, H5_ITER_INC, &index, on_attribute, &v);
}

herr_t on_link(hid_t group, const char* name, const H5L_info_t*, void* data) {
  auto* v = static_cast<Visit*>(data);
  const std::string path = std::string("/") + name;
  hid_t object = H5Oopen(group, name, H5P_DEFAULT);
  if (object < 0) return -1;
  if (H5Iget_type(object) == H5I_DATASET) {
    hid_t type = H5Dget_type(object), space = H5Dget_space(object);
    std::vector<unsigned char> bytes(size_t(H5Sget_simple_extent_npoints(space)) * H5Tget_size(type));
    if (!bytes.empty()) H5Dread(object, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
    (*v->out)[path] = bytes;
    H5Sclose(space);
    H5Tclose(type);
  }
  read_attributes(object, path, *v);
  H5Oclose(object);
  return 0;
}

}  // namespace

std::map<std::string, std::vector<unsigned char>> h5_contents(const std::string& path,
                                                              const std::set<std::string>& skip) {
  std::map<std::string, std::vector<unsigned char>> out;
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw std::runtime_error(path + ": cannot open as HDF5");
  Visit v{&out, &skip, ""};
  hid_t root = H5Gopen2(file, "/", H5P_DEFAULT);
  read_attributes(root, "/", v);
  H5Lvisit(root, H5_INDEX_NAME, H5_ITER_INC, on_link, &v);
  H5Gclose(root);
  H5Fclose(file);
  return out;
}

}  // namespace granflow::test
