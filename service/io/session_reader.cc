#include "io/session_reader.hh"

#include <algorithm>
#include <optional>

#include <H5Cpp.h>
#include <fmt/format.h>

#include "io/hdf5_errors.hh"
#include "model/errors.hh"

namespace granflow {

namespace {


std::vector<double> read_series(const H5::DataSet& ds, size_t n) {
  std::vector<double> v(n);
  H5::DataSpace file = ds.getSpace();
  hsize_t start = 0, count = n;
  file.selectHyperslab(H5S_SELECT_SET, &count, &start);
  H5::DataSpace mem(1, &count);
  if (n) ds.read(v.data(), H5::PredType::NATIVE_DOUBLE, mem, file);
  return v;
}

}  // namespace

struct SessionReader::Impl {
  H5::H5File file;
  H5::DataSet phi, velocity, stress, surface;
  std::optional<H5::DataSet> solid;  ///< absent in files written before /frames/solid
};

SessionReader::SessionReader(const std::string& path) : impl_(std::make_unique<Impl>()), path_(path) {
  install_hdf5_error_handler();
  hdf5_read_guard(path, "opening the session file", [&] {
    impl_->file.openFile(path, H5F_ACC_RDONLY);
    return 0;
  });
  hdf5_read_guard(path, "reading /grid (is this a granflow session file?)", [&] {
    H5::Group g = impl_->file.openGroup("/grid");
    auto int_attr = [&](const char* name) {
      int v = 0;
      g.openAttribute(name).read(H5::PredType::NATIVE_INT, &v);
      return v;
    };
    auto double_attr = [&](const char* name) {
      double v = 0;
      g.openAttribute(name).read(H5::PredType::NATIVE_DOUBLE, &v);
      return v;
    };
    grid_.nx = int_attr("nx");
    grid_.ny = int_attr("ny");
    grid_.nz = int_attr("nz");
    grid_.h = double_attr("h");
    grid_.hy = double_attr("hy");
    g.openAttribute("origin").read(H5::PredType::NATIVE_DOUBLE, grid_.origin);
    return 0;
  });
  hdf5_read_guard(path, "reading /frames", [&] {
    H5::DataSet t = impl_->file.openDataSet("/frames/time");
    hsize_t n = 0;
    t.getSpace().getSimpleExtentDims(&n);
    time_ = read_series(t, n);
    const std::vector<double> step = read_series(impl_->file.openDataSet("/frames/step"), n);
    for (size_t i = 1; i < n; ++i)
      if (step[i] > step[i - 1]) max_step_ = std::max(max_step_, (time_[i] - time_[i - 1]) / (step[i] - step[i - 1]));
    impl_->phi = impl_->file.openDataSet("/frames/phi");
    impl_->velocity = impl_->file.openDataSet("/frames/velocity");
    impl_->stress = impl_->file.openDataSet("/frames/stress");
    impl_->surface = impl_->file.openDataSet("/frames/surface");
    if (impl_->file.nameExists("/frames/solid")) impl_->solid = impl_->file.openDataSet("/frames/solid");
    if (impl_->file.nameExists("/frames/discharged"))
      discharged_ = read_series(impl_->file.openDataSet("/frames/discharged"), n);
    return 0;
  });
}

SessionReader::~SessionReader() = default;

SessionFrame SessionReader::frame(size_t index) const {
  if (index >= time_.size())
    throw DataError(fmt::format("{}: frame {} asked of {} frames", path_, index, time_.size()));
  SessionFrame f;
  auto read = [&](const H5::DataSet& ds, std::vector<float>& out, hsize_t components) {
    std::vector<hsize_t> start{index, 0, 0, 0}, count{1, hsize_t(grid_.nz), hsize_t(grid_.ny), hsize_t(grid_.nx)};
    if (components) {
      start.push_back(0);
      count.push_back(components);
    }
    H5::DataSpace file = ds.getSpace();
    if (file.getSimpleExtentNdims() != static_cast<int>(count.size()))
      throw DataError(fmt::format("{}: a frame dataset has {} dimensions, not {}", path_,
                                  file.getSimpleExtentNdims(), count.size()));
    file.selectHyperslab(H5S_SELECT_SET, count.data(), start.data());
    out.resize(grid_.cells() * (components ? components : 1));
    const hsize_t n = out.size();
    H5::DataSpace mem(1, &n);
    ds.read(out.data(), H5::PredType::NATIVE_FLOAT, mem, file);
  };
  hdf5_read_guard(path_, fmt::format("reading frame {}", index), [&] {
    read(impl_->phi, f.phi, 0);
    read(impl_->velocity, f.velocity, 3);
    read(impl_->stress, f.stress, 6);
    read(impl_->surface, f.surface, 0);
    if (impl_->solid) read(*impl_->solid, f.solid, 0);
    else f.solid.assign(grid_.cells(), 0.0f);
    return 0;
  });
  return f;
}

}  // namespace granflow
