#include "io/checkpoint_file.hh"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <system_error>

#include <H5Cpp.h>
#include <fmt/format.h>

#include "io/hdf5_abandon.hh"
#include "io/hdf5_errors.hh"
#include "io/write_journal.hh"
#include "model/errors.hh"

namespace granflow {

namespace {

// ---------------------------------------------------------------- writing

void write_string_attr(H5::H5Object& obj, const char* name, const std::string& value) {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  type.setCset(H5T_CSET_UTF8);
  obj.createAttribute(name, type, H5::DataSpace(H5S_SCALAR)).write(type, value);
}

template <class T>
void write_scalar(H5::H5Object& obj, const char* name, const H5::PredType& type, T value) {
  obj.createAttribute(name, type, H5::DataSpace(H5S_SCALAR)).write(type, &value);
}
void write_double(H5::H5Object& obj, const char* name, double v) { write_scalar(obj, name, H5::PredType::NATIVE_DOUBLE, v); }
void write_int64(H5::H5Object& obj, const char* name, std::int64_t v) {
  write_scalar(obj, name, H5::PredType::NATIVE_INT64, v);
}

/// A 1-D dataset holding `values` exactly (same type on disk as in memory).
template <class T>
void write_array(H5::Group& group, const char* name, const H5::PredType& type, const std::vector<T>& values) {
  const hsize_t n = values.size();
  H5::DataSet ds = group.createDataSet(name, type, H5::DataSpace(1, &n));
  if (n) ds.write(values.data(), type);
}

void write_doubles(H5::Group& g, const char* name, const std::vector<double>& v) {
  write_array(g, name, H5::PredType::NATIVE_DOUBLE, v);
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

/// Everything of the checkpoint into `file` (its groups closed on return).
void write_contents(H5::H5File& file, const Checkpoint& c) {
  H5::Group root = file.openGroup("/");
  const ModelState& m = c.state;
  const ContinuumState& f = m.continuum.fields;
  write_string_attr(root, "format", kCheckpointFormat);
  write_scalar(root, "format_version", H5::PredType::NATIVE_INT, kCheckpointFormatVersion);
  write_string_attr(root, "model", m.discrete ? "coupled" : "continuum");
  write_double(root, "time", f.time);
  write_int64(root, "step", f.step);
  write_string_attr(root, "created", utc_now());

  H5::Group scene = file.createGroup("/scene");
  write_string_attr(scene, "toml", c.scene_toml);

  H5::Group grid = file.createGroup("/grid");
  write_scalar(grid, "nx", H5::PredType::NATIVE_INT, c.grid.nx);
  write_scalar(grid, "ny", H5::PredType::NATIVE_INT, c.grid.ny);
  write_scalar(grid, "nz", H5::PredType::NATIVE_INT, c.grid.nz);
  write_double(grid, "h", c.grid.h);
  write_double(grid, "hy", c.grid.hy);

  H5::Group cont = file.createGroup("/continuum");
  write_doubles(cont, "velocity", f.velocity);
  write_doubles(cont, "node_mass", f.node_mass);
  write_doubles(cont, "force", f.force);
  write_doubles(cont, "stress", f.stress);
  write_doubles(cont, "viscous_stress", f.viscous_stress);
  write_doubles(cont, "phi", f.phi);
  write_doubles(cont, "level_set", f.level_set);
  write_doubles(cont, "fill", f.fill);
  write_doubles(cont, "fluidity", f.fluidity);
  write_doubles(cont, "plate_solid_fraction", m.continuum.plate_solid_fraction);
  write_double(cont, "time", f.time);
  write_int64(cont, "step", f.step);
  write_double(cont, "dt", f.dt);
  write_scalar(cont, "orifice_open", H5::PredType::NATIVE_INT, f.orifice_open ? 1 : 0);
  write_double(cont, "orifice_width", f.orifice_width);
  write_double(cont, "push_speed", f.push_speed);
  write_double(cont, "plate_height", f.plate_height);
  write_double(cont, "discharged_mass", f.discharged_mass);
  write_double(cont, "wave_speed", m.continuum.wave_speed);
  write_double(cont, "phi_capped", f.phi_clamps.capped);
  write_double(cont, "phi_feedback_capped", f.phi_clamps.feedback_capped);
  write_double(cont, "phi_feedback_capped_largest", f.phi_clamps.feedback_capped_largest);
  write_double(cont, "phi_floored", f.phi_clamps.floored);
  write_double(cont, "phi_stranded", f.phi_clamps.stranded);
  write_int64(cont, "phi_capped_cells", f.phi_clamps.capped_cells);

  if (m.discrete) {
    const DiscreteState& d = *m.discrete;
    H5::Group disc = file.createGroup("/discrete");
    H5::Group parts = file.createGroup("/discrete/particles");
    write_doubles(parts, "x", d.particles.x);
    write_doubles(parts, "y", d.particles.y);
    write_doubles(parts, "z", d.particles.z);
    write_doubles(parts, "diameter", d.particles.diameter);
    write_array(parts, "id", H5::PredType::NATIVE_INT64, d.particles.id);
    write_doubles(parts, "fall_speed", d.fall_speed);
    write_doubles(disc, "displacement", d.displacement);
    write_doubles(disc, "unrelaxed_strain", d.unrelaxed_strain);
    std::vector<double> record_time;
    std::vector<std::int64_t> record_count;
    for (const auto& [t, n] : d.discharge_record) record_time.push_back(t), record_count.push_back(n);
    write_doubles(disc, "discharge_record_time", record_time);
    write_array(disc, "discharge_record_count", H5::PredType::NATIVE_INT64, record_count);
    write_int64(disc, "steps_since_discrete", d.steps_since_discrete);
    write_double(disc, "time_of_discrete", d.time_of_discrete);
    write_double(disc, "max_node_displacement", d.max_node_displacement);
    write_int64(disc, "discrete_steps", d.discrete_steps);
    write_int64(disc, "initial_count", d.initial_count);
    write_int64(disc, "discharged", d.discharged);
    write_double(disc, "max_overlap", d.max_overlap);
    write_int64(disc, "last_active", d.last_active);
    write_scalar(disc, "recycle_state", H5::PredType::NATIVE_UINT64, d.recycle_state);
    write_int64(disc, "next_id", d.next_id);
    write_int64(disc, "particles_pushed_inside", d.particle_clamps.pushed_inside);
    write_double(disc, "particle_push_largest", d.particle_clamps.largest_push);
    write_double(disc, "particle_push_total", d.particle_clamps.total_push);
  }
}

void write_file(const std::string& path, const Checkpoint& c) {
  auto file = std::make_unique<H5::H5File>(path, H5F_ACC_TRUNC);
  try {
    write_contents(*file, c);
  } catch (...) {
    abandon_hdf5_file(file);  // a failed write is cut off (its temporary is removed)
    throw;
  }
  flush_and_close_hdf5_file(file);  // a failed close leaks it rather than closing twice (hdf5_abandon.hh)
}

/// fsync of a file or directory; throws OutputError.
void sync_path(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) throw OutputError(fmt::format("{}: cannot open to sync: {}", path, std::strerror(errno)));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw OutputError(fmt::format("{}: fsync failed: {}", path, std::strerror(err)));
}

// ---------------------------------------------------------------- reading

/// The reading side of one open file: every lookup names what it wanted.
class Reader {
 public:
  Reader(const std::string& path, H5::H5File& file) : path_(path), file_(file) {}

  [[noreturn]] void fail(const std::string& what) const { throw DataError(fmt::format("{}: {}", path_, what)); }

  H5::Group group(const std::string& name) const {
    if (!file_.nameExists(name)) fail(fmt::format("no group {} (a truncated or incomplete checkpoint?)", name));
    return file_.openGroup(name);
  }

  std::string string_attr(const H5::H5Object& obj, const char* name, const std::string& where) const {
    if (!obj.attrExists(name)) fail(fmt::format("no attribute {}{}", where, name));
    H5::Attribute a = obj.openAttribute(name);
    if (a.getTypeClass() != H5T_STRING) fail(fmt::format("attribute {}{} is not a string", where, name));
    std::string value;
    a.read(a.getStrType(), value);
    return value;
  }

  template <class T>
  T scalar(const H5::H5Object& obj, const char* name, const H5::PredType& type, const std::string& where) const {
    if (!obj.attrExists(name)) fail(fmt::format("no attribute {}/{}", where, name));
    H5::Attribute a = obj.openAttribute(name);
    if (a.getSpace().getSimpleExtentNpoints() != 1) fail(fmt::format("attribute {}/{} is not a scalar", where, name));
    T value{};
    a.read(type, &value);
    return value;
  }
  double real(const H5::H5Object& o, const char* n, const std::string& w) const {
    return scalar<double>(o, n, H5::PredType::NATIVE_DOUBLE, w);
  }
  std::int64_t int64(const H5::H5Object& o, const char* n, const std::string& w) const {
    return scalar<std::int64_t>(o, n, H5::PredType::NATIVE_INT64, w);
  }

  /// A 1-D dataset of `expected` values (any count when expected < 0).
  template <class T>
  std::vector<T> array(const H5::Group& g, const std::string& where, const char* name, const H5::PredType& type,
                       long expected) const {
    const std::string full = where + "/" + name;
    if (!g.nameExists(name)) fail(fmt::format("no dataset {}", full));
    H5::DataSet ds = g.openDataSet(name);
    H5::DataSpace space = ds.getSpace();
    if (space.getSimpleExtentNdims() != 1) fail(fmt::format("dataset {} is not 1-D", full));
    hsize_t n = 0;
    space.getSimpleExtentDims(&n);
    if (expected >= 0 && n != hsize_t(expected))
      fail(fmt::format("dataset {} holds {} values, the stored grid needs {}", full, n, expected));
    std::vector<T> v(n);
    if (n) ds.read(v.data(), type);
    return v;
  }
  std::vector<double> doubles(const H5::Group& g, const std::string& where, const char* name, long expected) const {
    return array<double>(g, where, name, H5::PredType::NATIVE_DOUBLE, expected);
  }

 private:
  const std::string& path_;
  H5::H5File& file_;
};

Checkpoint read_file(const std::string& path) {
  H5::H5File file(path, H5F_ACC_RDONLY);
  Reader r(path, file);
  H5::Group root = file.openGroup("/");
  if (!root.attrExists("format"))
    r.fail(fmt::format("not a granflow checkpoint (no root attribute 'format'; expected \"{}\")", kCheckpointFormat));
  const std::string format = r.string_attr(root, "format", "/");
  if (format != kCheckpointFormat)
    r.fail(fmt::format("not a granflow checkpoint: format \"{}\", expected \"{}\"", format, kCheckpointFormat));
  const int version = r.scalar<int>(root, "format_version", H5::PredType::NATIVE_INT, "");
  if (version != kCheckpointFormatVersion)
    r.fail(fmt::format("checkpoint format_version {}: this granflow reads version {}", version,
                       kCheckpointFormatVersion));
  const std::string model = r.string_attr(root, "model", "/");
  if (model != "coupled" && model != "continuum") r.fail(fmt::format("unknown model \"{}\"", model));

  Checkpoint c;
  c.scene_toml = r.string_attr(r.group("/scene"), "toml", "/scene/");

  H5::Group grid = r.group("/grid");
  c.grid.nx = r.scalar<int>(grid, "nx", H5::PredType::NATIVE_INT, "/grid");
  c.grid.ny = r.scalar<int>(grid, "ny", H5::PredType::NATIVE_INT, "/grid");
  c.grid.nz = r.scalar<int>(grid, "nz", H5::PredType::NATIVE_INT, "/grid");
  c.grid.h = r.real(grid, "h", "/grid");
  c.grid.hy = r.real(grid, "hy", "/grid");
  if (c.grid.nx <= 0 || c.grid.ny <= 0 || c.grid.nz <= 0 || !(c.grid.h > 0) || !(c.grid.hy > 0) ||
      double(c.grid.nx) * c.grid.ny * c.grid.nz > 1e9)
    r.fail(fmt::format("implausible grid {} x {} x {}, h = {}, hy = {}", c.grid.nx, c.grid.ny, c.grid.nz, c.grid.h,
                       c.grid.hy));
  const long nodes = long(c.grid.nodes()), cells = long(c.grid.cells());

  const std::string cw = "/continuum";
  H5::Group cont = r.group(cw);
  ContinuumState& f = c.state.continuum.fields;
  f.velocity = r.doubles(cont, cw, "velocity", 3 * nodes);
  f.node_mass = r.doubles(cont, cw, "node_mass", nodes);
  f.force = r.doubles(cont, cw, "force", 3 * nodes);
  f.stress = r.doubles(cont, cw, "stress", 6 * cells);
  f.viscous_stress = r.doubles(cont, cw, "viscous_stress", 6 * cells);
  f.phi = r.doubles(cont, cw, "phi", cells);
  f.level_set = r.doubles(cont, cw, "level_set", cells);
  f.fill = r.doubles(cont, cw, "fill", cells);
  f.fluidity = r.doubles(cont, cw, "fluidity", cells);
  c.state.continuum.plate_solid_fraction = r.doubles(cont, cw, "plate_solid_fraction", cells);
  f.time = r.real(cont, "time", cw);
  f.step = r.int64(cont, "step", cw);
  f.dt = r.real(cont, "dt", cw);
  f.orifice_open = r.scalar<int>(cont, "orifice_open", H5::PredType::NATIVE_INT, cw) != 0;
  f.orifice_width = r.real(cont, "orifice_width", cw);
  f.push_speed = r.real(cont, "push_speed", cw);
  f.plate_height = r.real(cont, "plate_height", cw);
  f.discharged_mass = r.real(cont, "discharged_mass", cw);
  c.state.continuum.wave_speed = r.real(cont, "wave_speed", cw);
  f.phi_clamps.capped = r.real(cont, "phi_capped", cw);
  f.phi_clamps.feedback_capped = r.real(cont, "phi_feedback_capped", cw);
  f.phi_clamps.feedback_capped_largest = r.real(cont, "phi_feedback_capped_largest", cw);
  f.phi_clamps.floored = r.real(cont, "phi_floored", cw);
  f.phi_clamps.stranded = r.real(cont, "phi_stranded", cw);
  f.phi_clamps.capped_cells = r.int64(cont, "phi_capped_cells", cw);

  if (model == "coupled") {
    const std::string dw = "/discrete", pw = "/discrete/particles";
    H5::Group disc = r.group(dw), parts = r.group(pw);
    DiscreteState& d = c.state.discrete.emplace();
    d.particles.x = r.doubles(parts, pw, "x", -1);
    const long n = long(d.particles.x.size());
    d.particles.y = r.doubles(parts, pw, "y", n);
    d.particles.z = r.doubles(parts, pw, "z", n);
    d.particles.diameter = r.doubles(parts, pw, "diameter", n);
    d.particles.id = r.array<std::int64_t>(parts, pw, "id", H5::PredType::NATIVE_INT64, n);
    d.fall_speed = r.doubles(parts, pw, "fall_speed", n);
    d.displacement = r.doubles(disc, dw, "displacement", 3 * nodes);
    d.unrelaxed_strain = r.doubles(disc, dw, "unrelaxed_strain", cells);
    const std::vector<double> record_time = r.doubles(disc, dw, "discharge_record_time", -1);
    const std::vector<std::int64_t> record_count =
        r.array<std::int64_t>(disc, dw, "discharge_record_count", H5::PredType::NATIVE_INT64, long(record_time.size()));
    for (size_t i = 0; i < record_time.size(); ++i) d.discharge_record.emplace_back(record_time[i], long(record_count[i]));
    d.steps_since_discrete = r.int64(disc, "steps_since_discrete", dw);
    d.time_of_discrete = r.real(disc, "time_of_discrete", dw);
    d.max_node_displacement = r.real(disc, "max_node_displacement", dw);
    d.discrete_steps = r.int64(disc, "discrete_steps", dw);
    d.initial_count = r.int64(disc, "initial_count", dw);
    d.discharged = r.int64(disc, "discharged", dw);
    d.max_overlap = r.real(disc, "max_overlap", dw);
    d.last_active = r.int64(disc, "last_active", dw);
    d.recycle_state = r.scalar<std::uint64_t>(disc, "recycle_state", H5::PredType::NATIVE_UINT64, dw);
    d.next_id = r.int64(disc, "next_id", dw);
    d.particle_clamps.pushed_inside = r.int64(disc, "particles_pushed_inside", dw);
    d.particle_clamps.largest_push = r.real(disc, "particle_push_largest", dw);
    d.particle_clamps.total_push = r.real(disc, "particle_push_total", dw);
  }
  return c;
}

}  // namespace

std::uintmax_t write_checkpoint(const std::string& path, const Checkpoint& checkpoint) {
  install_hdf5_error_handler();
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string tmp = (dir / (target.filename().string() + ".tmp-" + std::to_string(getpid()))).string();
  static std::atomic<long> written{0};
  const long number = ++written;
  write_journal::begin("checkpoint", number, path);
  try {
    hdf5_guard(tmp, "cannot write the checkpoint", [&] {
      write_file(tmp, checkpoint);
      return 0;
    });
    sync_path(tmp, false);
    std::error_code ec;
    fs::rename(tmp, target, ec);
    if (ec) throw OutputError(fmt::format("{}: cannot rename {} to it: {}", path, tmp, ec.message()));
    sync_path(dir.string(), true);
    write_journal::end("checkpoint", number, path);
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(target, ec);
  return ec ? 0 : size;
}

Checkpoint read_checkpoint(const std::string& path) {
  install_hdf5_error_handler();
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw DataError(fmt::format("{}: no such checkpoint file", path));
  htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 <= 0) throw DataError(fmt::format("{}: not an HDF5 file (so not a granflow checkpoint)", path));
  try {
    return hdf5_guard(path, "cannot read the checkpoint (truncated or damaged?)", [&] { return read_file(path); });
  } catch (const OutputError& e) {
    throw DataError(e.what());
  }
}

}  // namespace granflow
