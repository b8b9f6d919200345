#include "io/xdmf_sidecar.hh"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <span>
#include <vector>

#include <H5Cpp.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "io/hdf5_abandon.hh"
#include "io/hdf5_errors.hh"
#include "model/errors.hh"
#include "model/verify.hh"

namespace granflow {

namespace fs = std::filesystem;

namespace {

/// Tensor6 component k (xx xy xz yy yz zz) is the session's stress component
/// kTensor6FromSession[k] (session order xx yy zz yz xz xy).
constexpr hsize_t kTensor6FromSession[6] = {0, 5, 4, 1, 3, 2};
constexpr int kDeflateLevel = 1;
/// Bytes of velocity and stress read from the session at once (whole frames, at
/// least one), into buffers kept: page faults cost more than the reads' calls.
constexpr hsize_t kReadBlockBytes = 1 << 20;


/// An HDF5 C call's result; a negative one becomes H5::Exception (caught by the guards).
template <class T>
T checked(T result, const char* call) {
  if (result < 0) throw H5::Exception(call, "failed");
  return result;
}

std::vector<hsize_t> dims_of(const H5::DataSet& ds) {
  H5::DataSpace space = ds.getSpace();
  std::vector<hsize_t> dims(space.getSimpleExtentNdims());
  space.getSimpleExtentDims(dims.data());
  return dims;
}

/// What the sidecar needs of a session file.
struct SessionLayout {
  int nx = 0, ny = 0, nz = 0;    ///< cells
  double h = 0, hy = 0;          ///< spacing in x and z, in y, d
  double origin[3] = {0, 0, 0};  ///< x, y, z, d
  std::vector<double> time;      ///< frame times, tau (the complete frames)
  bool solid = false;            ///< has /frames/solid (files written before it was added do not)
  bool particles = false;        ///< has /particles
  hsize_t rows = 0;              ///< particle rows per snapshot (Nmax)
  std::vector<double> snapshot_time;   ///< tau, complete snapshots
  std::vector<hsize_t> present;        ///< particles present (rows 0 .. n-1) per snapshot
  hsize_t cells() const { return hsize_t(nx) * ny * nz; }
};

H5::H5File open_session(const std::string& path) {
  install_hdf5_error_handler();
  if (!fs::is_regular_file(path)) throw DataError(fmt::format("{}: no such session file", path));
  try {
    return H5::H5File(path, H5F_ACC_RDONLY);
  } catch (const H5::Exception&) {
    // A live SWMR recording opens only for SWMR reading.
    return hdf5_read_guard(path, "opening the session file (not HDF5, or truncated?)",
                      [&] { return H5::H5File(path, H5F_ACC_RDONLY | H5F_ACC_SWMR_READ); });
  }
}

std::vector<double> read_doubles(const H5::DataSet& ds) {
  const std::vector<hsize_t> dims = dims_of(ds);
  std::vector<double> v(dims.empty() ? 0 : dims[0]);
  if (!v.empty()) ds.read(v.data(), H5::PredType::NATIVE_DOUBLE);
  return v;
}

SessionLayout read_layout(const H5::H5File& file, const std::string& path) {
  SessionLayout s;
  hdf5_read_guard(path, "not a granflow session file (root attribute format)", [&] {
    H5::Attribute format = file.openAttribute("format");
    std::string value;
    format.read(format.getStrType(), value);
    if (value.find("granflow-session") != 0)
      throw DataError(fmt::format("{}: not a granflow session file (format = \"{}\")", path, value));
    int version = 0;
    file.openAttribute("format_version").read(H5::PredType::NATIVE_INT, &version);
    if (version < 1 || version > 2)
      throw DataError(fmt::format("{}: session format_version {} (this granflow reads 1 and 2)", path, version));
    return 0;
  });
  hdf5_read_guard(path, "reading /grid", [&] {
    H5::Group g = file.openGroup("/grid");
    g.openAttribute("nx").read(H5::PredType::NATIVE_INT, &s.nx);
    g.openAttribute("ny").read(H5::PredType::NATIVE_INT, &s.ny);
    g.openAttribute("nz").read(H5::PredType::NATIVE_INT, &s.nz);
    g.openAttribute("h").read(H5::PredType::NATIVE_DOUBLE, &s.h);
    g.openAttribute("hy").read(H5::PredType::NATIVE_DOUBLE, &s.hy);
    g.openAttribute("origin").read(H5::PredType::NATIVE_DOUBLE, s.origin);
    return 0;
  });
  if (s.nx < 1 || s.ny < 1 || s.nz < 1 || !(s.h > 0) || !(s.hy > 0))
    throw DataError(fmt::format("{}: bad /grid: {} x {} x {} cells, h = {}, hy = {}", path, s.nx, s.ny, s.nz, s.h, s.hy));
  hdf5_read_guard(path, "reading /frames", [&] {
    s.time = read_doubles(file.openDataSet("/frames/time"));
    const auto field = [&](const char* name, hsize_t components) {
      std::vector<hsize_t> dims = dims_of(file.openDataSet(name));
      std::vector<hsize_t> want{s.time.size(), hsize_t(s.nz), hsize_t(s.ny), hsize_t(s.nx)};
      if (components) want.push_back(components);
      bool ok = dims.size() == want.size() && dims[0] >= want[0];
      for (size_t i = 1; ok && i < dims.size(); ++i) ok = dims[i] == want[i];
      if (!ok)
        throw DataError(fmt::format("{}: {} has shape [{}], expected [>= {}][{}]", path, name, fmt::join(dims, "]["),
                                    want[0], fmt::join(want.begin() + 1, want.end(), "][")));
    };
    field("/frames/phi", 0);
    field("/frames/velocity", 3);
    field("/frames/stress", 6);
    field("/frames/surface", 0);
    s.solid = file.nameExists("/frames/solid");
    if (s.solid) field("/frames/solid", 0);
    return 0;
  });
  if (s.time.empty()) throw DataError(fmt::format("{}: the session has no frames", path));

  s.particles = hdf5_read_guard(path, "looking for /particles", [&] { return file.nameExists("/particles"); });
  if (s.particles) {
    hdf5_read_guard(path, "reading /particles/all", [&] {
      s.snapshot_time = read_doubles(file.openDataSet("/particles/all/position/time"));
      const hsize_t snapshots = s.snapshot_time.size();
      H5::DataSet position = file.openDataSet("/particles/all/position/value");
      H5::DataSet id = file.openDataSet("/particles/all/id/value");
      const std::vector<hsize_t> position_dims = dims_of(position), id_dims = dims_of(id),
                                 diameter_dims = dims_of(file.openDataSet("/particles/all/diameter/value"));
      if (position_dims.size() != 3 || position_dims[2] != 3 || id_dims.size() != 2 || diameter_dims.size() != 2 ||
          position_dims[0] < snapshots || id_dims[0] < snapshots || diameter_dims[0] < snapshots ||
          id_dims[1] != position_dims[1] || diameter_dims[1] != id_dims[1])
        throw DataError(fmt::format("{}: /particles/all value datasets do not match {} snapshots of the same rows",
                                    path, snapshots));
      // Present particles fill rows 0 .. n-1 of each snapshot (id -1 after them).
      const hsize_t rows = s.rows = id_dims[1];
      std::vector<int64_t> ids(rows);
      H5::DataSpace file_space = id.getSpace();
      const H5::DataSpace mem(1, &rows);
      for (hsize_t k = 0; k < snapshots; ++k) {
        const hsize_t start[2] = {k, 0}, count[2] = {1, rows};
        file_space.selectHyperslab(H5S_SELECT_SET, count, start);
        if (rows) id.read(ids.data(), H5::PredType::NATIVE_INT64, mem, file_space);
        hsize_t n = 0;
        while (n < rows && ids[n] >= 0) ++n;
        s.present.push_back(n);
      }
      return 0;
    });
  }
  return s;
}

/// A hyperslab: start and count per dimension.
struct Slab {
  std::vector<hsize_t> start, count;
};

/// One mapping of a virtual dataset: `target` of the virtual dataset shows `source`
/// of the source dataset (same number of elements, same shape but for 1-extents).
struct VirtualMapping {
  Slab target, source;
};

/// Creates the virtual dataset `name` of `dims` and `type` in `group`, made of
/// `mappings` of the dataset `source_dataset` (extent `source_dims`) of the file
/// `source_file` (relative to the directory of the file holding `group`). Rows no
/// mapping covers read as `fill` (of `type`).
void create_virtual(H5::Group& group, const std::string& name, const H5::PredType& type,
                    const std::vector<hsize_t>& dims, const std::string& source_file,
                    const std::string& source_dataset, const std::vector<hsize_t>& source_dims,
                    const std::vector<VirtualMapping>& mappings, const void* fill) {
  H5::DataSpace target(int(dims.size()), dims.data());
  H5::DataSpace source(int(source_dims.size()), source_dims.data());
  H5::DSetCreatPropList props;
  props.setFillValue(type, fill);
  for (const VirtualMapping& m : mappings) {
    target.selectHyperslab(H5S_SELECT_SET, m.target.count.data(), m.target.start.data());
    source.selectHyperslab(H5S_SELECT_SET, m.source.count.data(), m.source.start.data());
    checked(H5Pset_virtual(props.getId(), target.getId(), source_file.c_str(), source_dataset.c_str(),
                           source.getId()),
            "H5Pset_virtual");
  }
  target.selectAll();
  group.createDataSet(name, type, target, props);
}

/// A compressed dataset of one frame's values (`dims`, float32). Deflate is
/// about a fifth of the sidecar's time (zlib set up per dataset) for 1.4:1; kept
/// for the daemon's long recordings, whose sidecars it keeps small.
void write_floats(H5::Group& group, const std::string& name, const std::vector<hsize_t>& dims,
                  const std::vector<float>& values) {
  H5::DataSpace space(int(dims.size()), dims.data());
  H5::DSetCreatPropList props;
  props.setChunk(int(dims.size()), dims.data());
  props.setShuffle();
  props.setDeflate(kDeflateLevel);
  group.createDataSet(name, H5::PredType::IEEE_F32LE, space, props).write(values.data(), H5::PredType::NATIVE_FLOAT);
}

/// Reads frames `first` .. `first + n - 1` of a [T][nz][ny][nx][components] float
/// dataset into `out`, through a memory space of the selection's own shape (with a
/// flat one HDF5 maps the chunks element by element).
void read_frames(const H5::DataSet& ds, const SessionLayout& s, hsize_t first, hsize_t n, hsize_t components,
                 std::vector<float>& out) {
  const hsize_t start[5] = {first, 0, 0, 0, 0}, count[5] = {n, hsize_t(s.nz), hsize_t(s.ny), hsize_t(s.nx), components};
  H5::DataSpace file_space = ds.getSpace();
  file_space.selectHyperslab(H5S_SELECT_SET, count, start);
  out.resize(n * s.cells() * components);
  const H5::DataSpace mem(5, count);
  ds.read(out.data(), H5::PredType::NATIVE_FLOAT, mem, file_space);
}

/// A temporary file in `final_path`'s directory (created empty, closed), to be
/// renamed to `final_path` by commit().
std::string make_temporary(const fs::path& final_path) {
  std::string pattern =
      (final_path.parent_path() / ("." + final_path.filename().string() + ".tmp-XXXXXX")).string();
  const int fd = ::mkstemp(pattern.data());
  if (fd >= 0) ::fchmod(fd, 0644);  // mkstemp's 0600 would hide the sidecar from other users
  if (fd < 0)
    throw OutputError(fmt::format("{}: cannot create a file in {}: {}", final_path.string(),
                                  final_path.parent_path().string(), std::strerror(errno)));
  ::close(fd);
  return pattern;
}

void fsync_path(const std::string& path, int flags, const std::string& what) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    throw OutputError(fmt::format("{}: cannot sync {}: {}", path, what, std::strerror(err)));
  }
  ::close(fd);
}

/// fsync `temporary`, rename it to `final_path`, fsync the directory.
void commit(const std::string& temporary, const fs::path& final_path) {
  fsync_path(temporary, O_RDONLY, "the file");
  if (std::rename(temporary.c_str(), final_path.c_str()) != 0) {
    const int err = errno;
    ::unlink(temporary.c_str());
    throw OutputError(fmt::format("{}: cannot rename {} to it: {}", final_path.string(), temporary,
                                  std::strerror(err)));
  }
  fsync_path(final_path.parent_path().string(), O_RDONLY | O_DIRECTORY, "its directory");
}

/// Removes the temporary file unless released (on any failure before commit).
struct TemporaryGuard {
  std::string path;
  ~TemporaryGuard() {
    if (!path.empty()) ::unlink(path.c_str());
  }
};

/// `<DataItem>` naming `dataset` of the companion.
std::string data_item(const std::string& companion, const std::string& dataset, const std::string& dims,
                      const char* number_type = "Float", int precision = 4) {
  return fmt::format(R"(<DataItem Dimensions="{}" NumberType="{}" Precision="{}" Format="HDF">{}:{}</DataItem>)", dims,
                     number_type, precision, companion, dataset);
}

/// XML-escapes a file name for element text.
std::string xml_text(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else out += c;
  }
  return out;
}

std::string xdmf_text(const SessionLayout& s, const std::string& companion_name) {
  const std::string c = xml_text(companion_name);
  const std::string cells = fmt::format("{} {} {}", s.nz, s.ny, s.nx);
  std::string x;
  x += "<?xml version=\"1.0\" ?>\n";
  x += "<!-- XDMF sidecar of a granflow session: open this file in ParaView (docs/session.md). -->\n";
  x += "<Xdmf Version=\"3.0\">\n<Domain>\n";
  x += "<Grid Name=\"fields\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (size_t k = 0; k < s.time.size(); ++k) {
    const std::string f = fmt::format("/frame_{}/", k);
    x += fmt::format("<Grid Name=\"frame {}\" GridType=\"Uniform\">\n<Time Value=\"{}\"/>\n", k, s.time[k]);
    // Node counts and origin / spacing in z y x order.
    x += fmt::format("<Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"{} {} {}\"/>\n", s.nz + 1, s.ny + 1,
                     s.nx + 1);
    x += fmt::format(
        "<Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n<DataItem Dimensions=\"3\" Format=\"XML\">{} {} {}</DataItem>\n"
        "<DataItem Dimensions=\"3\" Format=\"XML\">{} {} {}</DataItem>\n</Geometry>\n",
        s.origin[2], s.origin[1], s.origin[0], s.h, s.hy, s.h);
    const auto attribute = [&](const char* name, const char* type, const std::string& dims) {
      x += fmt::format("<Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Cell\">\n{}\n</Attribute>\n", name, type,
                       data_item(c, f + name, dims));
    };
    attribute("phi", "Scalar", cells);
    attribute("speed", "Scalar", cells);
    attribute("velocity", "Vector", cells + " 3");
    attribute("pressure", "Scalar", cells);
    attribute("stress", "Tensor6", cells + " 6");
    attribute("surface", "Scalar", cells);
    if (s.solid) attribute("solid", "Scalar", cells);
    x += "</Grid>\n";
  }
  x += "</Grid>\n";
  if (s.particles) {
    x += "<Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (size_t k = 0; k < s.snapshot_time.size(); ++k) {
      const hsize_t n = s.present[k];
      if (n == 0) continue;
      const std::string p = fmt::format("/snapshot_{}/", k);
      x += fmt::format("<Grid Name=\"snapshot {}\" GridType=\"Uniform\">\n<Time Value=\"{}\"/>\n", k,
                       s.snapshot_time[k]);
      x += fmt::format("<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" NodesPerElement=\"1\">\n{}\n"
                       "</Topology>\n",
                       n, data_item(c, p + "vertices", fmt::format("{}", n), "Int", 8));
      x += fmt::format("<Geometry GeometryType=\"XYZ\">\n{}\n</Geometry>\n",
                       data_item(c, p + "position", fmt::format("{} 3", n)));
      x += fmt::format("<Attribute Name=\"id\" AttributeType=\"Scalar\" Center=\"Node\">\n{}\n</Attribute>\n",
                       data_item(c, p + "id", fmt::format("{}", n), "Int", 8));
      x += fmt::format("<Attribute Name=\"diameter\" AttributeType=\"Scalar\" Center=\"Node\">\n{}\n</Attribute>\n",
                       data_item(c, p + "diameter", fmt::format("{}", n)));
      x += "</Grid>\n";
    }
    x += "</Grid>\n";
  }
  x += "</Domain>\n</Xdmf>\n";
  return x;
}

void write_text(const std::string& path, const std::string& text, const std::string& final_path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_TRUNC);
  size_t done = 0;
  while (fd >= 0 && done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += size_t(n);
  }
  const int err = errno;
  if (fd >= 0) ::close(fd);
  if (done < text.size()) throw OutputError(fmt::format("{}: cannot write: {}", final_path, std::strerror(err)));
}

/// Same file (or the same path once made absolute)?
bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
  return fs::absolute(a).lexically_normal() == fs::absolute(b).lexically_normal();
}

}  // namespace

std::string default_xdmf_path(const std::string& h5_path) {
  return fs::path(h5_path).replace_extension(".xdmf").string();
}

struct XdmfSidecarBuilder::Impl {
  std::string xdmf_path;           ///< as given (or the default beside the session)
  fs::path xdmf, companion;        ///< absolute
  std::string session_name;        ///< the session relative to the companion's directory
  SessionLayout s;                 ///< the grid, and the frames and snapshots added so far
  TemporaryGuard companion_tmp;    ///< the companion being written
  /// The companion, on the heap so that one whose writes failed can be cut off
  /// and, if its close fails, leaked (io/hdf5_abandon.hh).
  std::unique_ptr<H5::H5File> out_holder = std::make_unique<H5::H5File>();
  H5::H5File& out = *out_holder;
  std::vector<float> speed, pressure;
  bool finished = false;
  bool failed = false;  ///< a write to the companion failed (it is cut off, not closed)
};

XdmfSidecarBuilder::XdmfSidecarBuilder(const std::string& h5_path, const SidecarLayout& layout,
                                       const std::string& xdmf_path_in)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.xdmf_path = xdmf_path_in.empty() ? default_xdmf_path(h5_path) : xdmf_path_in;
  m.xdmf = fs::absolute(m.xdmf_path);
  m.companion = fs::path(m.xdmf.string() + ".h5");
  if (same_file(m.xdmf, h5_path) || same_file(m.companion, h5_path))
    throw UsageError(fmt::format("{}: the sidecar would overwrite the session file itself", m.xdmf_path));
  std::error_code ec;
  const fs::path dir = m.xdmf.parent_path();
  if (!fs::is_directory(dir, ec))
    throw OutputError(fmt::format("{}: no such directory {}", m.xdmf_path, dir.string()));
  fs::path session_name = fs::relative(fs::absolute(h5_path), dir, ec);
  if (ec || session_name.empty()) session_name = fs::absolute(h5_path);
  m.session_name = session_name.string();

  SessionLayout& s = m.s;
  s.nx = layout.nx, s.ny = layout.ny, s.nz = layout.nz, s.h = layout.h, s.hy = layout.hy;
  std::copy(layout.origin, layout.origin + 3, s.origin);
  s.solid = layout.solid;
  s.particles = layout.particle_rows > 0;
  s.rows = hsize_t(std::max<int64_t>(0, layout.particle_rows));
  m.speed.resize(s.cells()), m.pressure.resize(s.cells());

  install_hdf5_error_handler();
  m.companion_tmp.path = make_temporary(m.companion);
  try {
    create_companion(m);
  } catch (...) {
    abandon_hdf5_file(m.out_holder);  // made but not finished: cut off (io/hdf5_abandon.hh)
    throw;
  }
}

void XdmfSidecarBuilder::create_companion(Impl& m) {
  const SessionLayout& s = m.s;
  const std::string& path = m.companion_tmp.path;
  m.out = hdf5_guard(path, "cannot create the XDMF companion", [&] {
    // HDF5 1.10 format (virtual datasets need it anyway): compact headers and
    // single-chunk indexes keep the thousands of small datasets small. Each
    // dataset leaves the metadata cache when closed: kept, their decoded virtual
    // layouts grew the heap by 25 MB, page by page.
    H5::FileAccPropList access;
    access.setLibverBounds(H5F_LIBVER_V110, H5F_LIBVER_V110);
    checked(H5Pset_evict_on_close(access.getId(), true), "H5Pset_evict_on_close");
    return H5::H5File(path, H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, access);
  });
  if (s.particles) hdf5_guard(path, "writing the vertex numbers of the XDMF companion", [&] {
    // Vertex numbers 0 .. Nmax-1: each snapshot's Polyvertex connectivity is its first n.
    std::vector<int64_t> numbers(s.rows);
    for (hsize_t i = 0; i < s.rows; ++i) numbers[i] = int64_t(i);
    H5::DataSpace space(1, &s.rows);
    H5::DSetCreatPropList props;
    const hsize_t chunk = std::max<hsize_t>(1, std::min<hsize_t>(s.rows, 1 << 16));
    props.setChunk(1, &chunk);
    props.setDeflate(kDeflateLevel);
    m.out.createDataSet("/vertex_numbers", H5::PredType::STD_I64LE, space, props)
        .write(numbers.data(), H5::PredType::NATIVE_INT64);
    return 0;
  });
}

XdmfSidecarBuilder::~XdmfSidecarBuilder() {
  // An unfinished companion is not kept (its temporary is removed). One whose
  // writes failed is cut off, not closed (hdf5_abandon.hh).
  Impl& m = *impl_;
  if (m.finished) return;
  if (m.failed) {
    abandon_hdf5_file(m.out_holder);
    return;
  }
  try {
    close_hdf5_file(m.out_holder);
  } catch (...) {
  }
}

void XdmfSidecarBuilder::add_frame(double time, std::span<const float> velocity, std::span<const float> stress) {
  Impl& m = *impl_;
  SessionLayout& s = m.s;
  VERIFY(!m.finished, "add_frame() on a finished sidecar");
  VERIFY(velocity.size() == 3 * s.cells() && stress.size() == 6 * s.cells(), "frame fields of the wrong size");
  for (hsize_t c = 0; c < s.cells(); ++c) {
    const double vx = velocity[3 * c], vy = velocity[3 * c + 1], vz = velocity[3 * c + 2];
    m.speed[c] = float(std::sqrt(vx * vx + vy * vy + vz * vz));
    m.pressure[c] = float(-(double(stress[6 * c]) + stress[6 * c + 1] + stress[6 * c + 2]) / 3.0);
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const hsize_t k = s.time.size(), nz = s.nz, ny = s.ny, nx = s.nx;
  try {
    hdf5_guard(m.companion_tmp.path, fmt::format("writing frame {} of the XDMF companion", k), [&] {
      H5::Group g = m.out.createGroup(fmt::format("/frame_{}", k));
      // The session's frame k, in its series as they are now (k + 1 frames; they
      // grow later, the mapped slice does not move).
      const std::vector<hsize_t> scalar{nz, ny, nx}, scalar_source{k + 1, nz, ny, nx};
      const VirtualMapping whole{{{0, 0, 0}, scalar}, {{k, 0, 0, 0}, {1, nz, ny, nx}}};
      create_virtual(g, "phi", H5::PredType::IEEE_F32LE, scalar, m.session_name, "/frames/phi", scalar_source, {whole},
                     &nan);
      create_virtual(g, "surface", H5::PredType::IEEE_F32LE, scalar, m.session_name, "/frames/surface", scalar_source,
                     {whole}, &nan);
      if (s.solid)
        create_virtual(g, "solid", H5::PredType::IEEE_F32LE, scalar, m.session_name, "/frames/solid", scalar_source,
                       {whole}, &nan);
      const VirtualMapping vectors{{{0, 0, 0, 0}, {nz, ny, nx, 3}}, {{k, 0, 0, 0, 0}, {1, nz, ny, nx, 3}}};
      create_virtual(g, "velocity", H5::PredType::IEEE_F32LE, {nz, ny, nx, 3}, m.session_name, "/frames/velocity",
                     {k + 1, nz, ny, nx, 3}, {vectors}, &nan);
      std::vector<VirtualMapping> tensor;
      for (hsize_t q = 0; q < 6; ++q)
        tensor.push_back({{{0, 0, 0, q}, {nz, ny, nx, 1}}, {{k, 0, 0, 0, kTensor6FromSession[q]}, {1, nz, ny, nx, 1}}});
      create_virtual(g, "stress", H5::PredType::IEEE_F32LE, {nz, ny, nx, 6}, m.session_name, "/frames/stress",
                     {k + 1, nz, ny, nx, 6}, tensor, &nan);
      write_floats(g, "speed", scalar, m.speed);
      write_floats(g, "pressure", scalar, m.pressure);
      return 0;
    });
  } catch (...) {
    m.failed = true;  // cut off, not closed (the destructor)
    throw;
  }
  s.time.push_back(time);
}

void XdmfSidecarBuilder::add_snapshot(double time, int64_t present) {
  Impl& m = *impl_;
  SessionLayout& s = m.s;
  VERIFY(!m.finished, "add_snapshot() on a finished sidecar");
  VERIFY(s.particles && present >= 0 && hsize_t(present) <= s.rows, "a snapshot of a session without those particles");
  const hsize_t k = s.snapshot_time.size(), n = hsize_t(present), rows = s.rows;
  try {
    if (n > 0) hdf5_guard(m.companion_tmp.path, "writing the particle snapshots of the XDMF companion", [&] {
      const float nan = std::numeric_limits<float>::quiet_NaN();
      const int64_t no_id = -1;
      // The rows present of the session's snapshot k (no reader meets the NaN rows).
      H5::Group g = m.out.createGroup(fmt::format("/snapshot_{}", k));
      create_virtual(g, "position", H5::PredType::IEEE_F32LE, {n, 3}, m.session_name, "/particles/all/position/value",
                     {k + 1, rows, 3}, {{{{0, 0}, {n, 3}}, {{k, 0, 0}, {1, n, 3}}}}, &nan);
      create_virtual(g, "id", H5::PredType::STD_I64LE, {n}, m.session_name, "/particles/all/id/value", {k + 1, rows},
                     {{{{0}, {n}}, {{k, 0}, {1, n}}}}, &no_id);
      create_virtual(g, "diameter", H5::PredType::IEEE_F32LE, {n}, m.session_name, "/particles/all/diameter/value",
                     {k + 1, rows}, {{{{0}, {n}}, {{k, 0}, {1, n}}}}, &nan);
      create_virtual(g, "vertices", H5::PredType::STD_I64LE, {n}, ".", "/vertex_numbers", {rows},
                     {{{{0}, {n}}, {{0}, {n}}}}, &no_id);
      return 0;
    });
  } catch (...) {
    m.failed = true;  // cut off, not closed (the destructor)
    throw;
  }
  s.snapshot_time.push_back(time);
  s.present.push_back(n);
}

long XdmfSidecarBuilder::frames() const { return long(impl_->s.time.size()); }

XdmfSidecar XdmfSidecarBuilder::finish() {
  Impl& m = *impl_;
  VERIFY(!m.finished, "finish() twice");
  m.finished = true;
  hdf5_guard(m.companion_tmp.path, "cannot close the XDMF companion", [&] {
    flush_and_close_hdf5_file(m.out_holder);
    return 0;
  });
  TemporaryGuard xdmf_tmp{make_temporary(m.xdmf)};
  write_text(xdmf_tmp.path, xdmf_text(m.s, m.companion.filename().string()), m.xdmf_path);
  commit(m.companion_tmp.path, m.companion);
  m.companion_tmp.path.clear();
  commit(xdmf_tmp.path, m.xdmf);
  xdmf_tmp.path.clear();

  XdmfSidecar out;
  out.xdmf_path = m.xdmf_path;
  out.companion_path = m.xdmf_path + ".h5";
  out.frames = long(m.s.time.size());
  for (hsize_t n : m.s.present) out.snapshots += n > 0;
  std::error_code ec;
  out.bytes = fs::file_size(m.xdmf, ec) + fs::file_size(m.companion, ec);
  return out;
}

XdmfSidecar write_xdmf_sidecar(const std::string& h5_path, const std::string& xdmf_path) {
  const H5::H5File session = open_session(h5_path);
  const SessionLayout s = read_layout(session, h5_path);
  SidecarLayout layout;
  layout.nx = s.nx, layout.ny = s.ny, layout.nz = s.nz, layout.h = s.h, layout.hy = s.hy;
  std::copy(s.origin, s.origin + 3, layout.origin);
  layout.solid = s.solid;
  layout.particle_rows = s.particles ? int64_t(s.rows) : 0;
  XdmfSidecarBuilder builder(h5_path, layout, xdmf_path);

  H5::DataSet velocity_ds, stress_ds;
  hdf5_read_guard(h5_path, "reading /frames", [&] {
    velocity_ds = session.openDataSet("/frames/velocity");
    stress_ds = session.openDataSet("/frames/stress");
    return 0;
  });
  const hsize_t frames = s.time.size(), block = std::max<hsize_t>(1, kReadBlockBytes / (s.cells() * 9 * sizeof(float)));
  std::vector<float> velocity, stress;
  for (hsize_t first = 0; first < frames; first += block) {
    const hsize_t n = std::min(block, frames - first);
    hdf5_read_guard(h5_path, fmt::format("reading frames {} to {}", first, first + n - 1), [&] {
      read_frames(velocity_ds, s, first, n, 3, velocity);
      read_frames(stress_ds, s, first, n, 6, stress);
      return 0;
    });
    for (hsize_t k = first; k < first + n; ++k)
      builder.add_frame(s.time[k], std::span<const float>(velocity).subspan((k - first) * s.cells() * 3, s.cells() * 3),
                        std::span<const float>(stress).subspan((k - first) * s.cells() * 6, s.cells() * 6));
  }
  for (size_t k = 0; k < s.snapshot_time.size(); ++k) builder.add_snapshot(s.snapshot_time[k], int64_t(s.present[k]));
  return builder.finish();
}

}  // namespace granflow
