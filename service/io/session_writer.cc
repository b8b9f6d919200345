#include "io/session_writer.hh"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <H5Cpp.h>

#include "io/hdf5_errors.hh"
#include "model/verify.hh"

namespace granflow {

namespace {

constexpr hsize_t kSeriesChunk = 1024;  // frames per chunk of /frames/time and /frames/step
constexpr int kDeflateLevel = 1;

void write_string_attr(H5::H5Object& obj, const char* name, const std::string& value) {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  type.setCset(H5T_CSET_UTF8);
  obj.createAttribute(name, type, H5::DataSpace(H5S_SCALAR)).write(type, value);
}

void write_int_attr(H5::H5Object& obj, const char* name, int value) {
  obj.createAttribute(name, H5::PredType::NATIVE_INT, H5::DataSpace(H5S_SCALAR)).write(H5::PredType::NATIVE_INT, &value);
}

void write_double_attr(H5::H5Object& obj, const char* name, const std::vector<double>& values) {
  const hsize_t n = values.size();
  H5::DataSpace space = n == 1 ? H5::DataSpace(H5S_SCALAR) : H5::DataSpace(1, &n);
  obj.createAttribute(name, H5::PredType::NATIVE_DOUBLE, space).write(H5::PredType::NATIVE_DOUBLE, values.data());
}

void write_int_array_attr(H5::H5Object& obj, const char* name, const std::vector<int>& values) {
  const hsize_t n = values.size();
  obj.createAttribute(name, H5::PredType::NATIVE_INT, H5::DataSpace(1, &n)).write(H5::PredType::NATIVE_INT, values.data());
}

/// A 1-D attribute of fixed-length strings (H5MD wants boundary as such).
void write_string_array_attr(H5::H5Object& obj, const char* name, const std::vector<std::string>& values) {
  size_t len = 1;
  for (const auto& v : values) len = std::max(len, v.size() + 1);
  std::vector<char> buf(values.size() * len, '\0');
  for (size_t i = 0; i < values.size(); ++i) values[i].copy(&buf[i * len], values[i].size());
  H5::StrType type(H5::PredType::C_S1, len);
  const hsize_t n = values.size();
  obj.createAttribute(name, type, H5::DataSpace(1, &n)).write(type, buf.data());
}

/// An empty, extendible series [0][frame_dims...] of `type`; `fill` (optional,
/// of `fill_type`) is the value of rows never written.
H5::DataSet create_series(H5::Group& group, const char* name, const H5::PredType& type,
                          const std::vector<hsize_t>& frame_dims, bool field, const void* fill = nullptr,
                          const H5::PredType& fill_type = H5::PredType::NATIVE_DOUBLE) {
  std::vector<hsize_t> dims{0}, maxdims{H5S_UNLIMITED}, chunk{field ? hsize_t(1) : kSeriesChunk};
  for (hsize_t d : frame_dims) {
    dims.push_back(d);
    maxdims.push_back(d);
    chunk.push_back(d);
  }
  H5::DSetCreatPropList props;
  props.setChunk(static_cast<int>(chunk.size()), chunk.data());
  if (field) {
    props.setShuffle();
    props.setDeflate(kDeflateLevel);
  }
  if (fill) props.setFillValue(fill_type, fill);
  H5::DataSpace space(static_cast<int>(dims.size()), dims.data(), maxdims.data());
  return group.createDataSet(name, type, space, props);
}

/// Grows `ds` to `index + 1` frames and writes frame `index` from `data` (of `mem`).
void append_frame(H5::DataSet& ds, hsize_t index, const void* data, const H5::PredType& mem) {
  H5::DataSpace current = ds.getSpace();
  const int rank = current.getSimpleExtentNdims();
  std::vector<hsize_t> dims(rank);
  current.getSimpleExtentDims(dims.data());
  dims[0] = index + 1;
  ds.extend(dims.data());

  std::vector<hsize_t> start(rank, 0), count = dims;
  start[0] = index;
  count[0] = 1;
  H5::DataSpace file_space = ds.getSpace();
  file_space.selectHyperslab(H5S_SELECT_SET, count.data(), start.data());
  H5::DataSpace mem_space(rank, count.data());
  ds.write(data, mem, mem_space, file_space);
}

}  // namespace

struct SessionWriter::Impl {
  std::string path;
  Grid grid;
  H5::H5File file;
  H5::DataSet time, step, phi, velocity, stress, surface;
  long frames = 0;
  bool open = false;
  std::vector<float> buffer;  // one field of one frame as float32

  // Coupled runs only (has_particles):
  bool has_particles = false;
  int64_t max_particles = 0;
  H5::DataSet discharged, particles_in;               // per frame
  H5::DataSet position, id, diameter, snap_step, snap_time;  // per snapshot
  long snapshots = 0;
  std::vector<int64_t> id_buffer;

  /// Every open dataset (to close them).
  std::vector<H5::DataSet*> datasets() {
    std::vector<H5::DataSet*> all{&time, &step, &phi, &velocity, &stress, &surface};
    if (has_particles)
      for (H5::DataSet* ds : {&discharged, &particles_in, &position, &id, &diameter, &snap_step, &snap_time})
        all.push_back(ds);
    return all;
  }

  /// /frames/discharged, /frames/particles_in, /h5md and /particles/all.
  void create_particle_groups(const ParticleRecording& r);
};

void SessionWriter::Impl::create_particle_groups(const ParticleRecording& r) {
  has_particles = true;
  max_particles = r.max_particles;
  H5::Group f = file.openGroup("/frames");
  discharged = create_series(f, "discharged", H5::PredType::STD_I64LE, {}, false);
  particles_in = create_series(f, "particles_in", H5::PredType::STD_I64LE, {}, false);
  write_string_attr(discharged, "units", "particles (cumulative, out through the orifice)");
  write_string_attr(particles_in, "units", "particles (in the container)");

  H5::Group h5md = file.createGroup("/h5md");
  write_int_array_attr(h5md, "version", {1, 1});
  H5::Group author = h5md.createGroup("author");
  write_string_attr(author, "name", r.author);
  H5::Group creator = h5md.createGroup("creator");
  write_string_attr(creator, "name", "granflow");
  write_string_attr(creator, "version", r.creator_version);

  file.createGroup("/particles");
  H5::Group all = file.createGroup("/particles/all");
  H5::Group box = all.createGroup("box");
  write_int_attr(box, "dimension", 3);
  write_string_array_attr(box, "boundary", {"none", "periodic", "none"});
  const hsize_t three = 3;
  H5::DataSet edges = box.createDataSet("edges", H5::PredType::IEEE_F64LE, H5::DataSpace(1, &three));
  edges.write(r.box, H5::PredType::NATIVE_DOUBLE);
  write_string_attr(edges, "unit", "d");

  const hsize_t n = static_cast<hsize_t>(max_particles);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const int64_t absent = -1;
  H5::Group pos = all.createGroup("position");
  position = create_series(pos, "value", H5::PredType::IEEE_F32LE, {n, 3}, true, &nan, H5::PredType::NATIVE_FLOAT);
  write_string_attr(position, "unit", "d");
  snap_step = create_series(pos, "step", H5::PredType::STD_I64LE, {}, false);
  snap_time = create_series(pos, "time", H5::PredType::IEEE_F64LE, {}, false);
  write_string_attr(snap_time, "unit", "tau");
  H5::Group idg = all.createGroup("id");
  id = create_series(idg, "value", H5::PredType::STD_I64LE, {n}, true, &absent, H5::PredType::NATIVE_INT64);
  H5::Group dia = all.createGroup("diameter");
  diameter = create_series(dia, "value", H5::PredType::IEEE_F32LE, {n}, true, &nan, H5::PredType::NATIVE_FLOAT);
  write_string_attr(diameter, "unit", "d");
  for (H5::Group* g : {&idg, &dia}) {  // one step/time pair, shared by hard links
    g->link(H5L_TYPE_HARD, "/particles/all/position/step", "step");
    g->link(H5L_TYPE_HARD, "/particles/all/position/time", "time");
  }
}

SessionWriter::SessionWriter(const std::string& path, const Grid& grid, const std::string& scene_toml,
                             const ParticleRecording* particles)
    : impl_(std::make_unique<Impl>()) {
  install_hdf5_error_handler();
  impl_->path = path;
  impl_->grid = grid;
  VERIFY(grid.nx > 0 && grid.ny > 0 && grid.nz > 0, "session grid must have cells");
  hdf5_guard(path, "cannot create the session file", [&] {
    Impl& m = *impl_;
    m.file = H5::H5File(path, H5F_ACC_TRUNC);
    m.open = true;
    write_string_attr(m.file, "format", "granflow-session");
    write_int_attr(m.file, "format_version", 1);

    H5::Group scene = m.file.createGroup("/scene");
    write_string_attr(scene, "toml", scene_toml);

    H5::Group g = m.file.createGroup("/grid");
    write_int_attr(g, "nx", grid.nx);
    write_int_attr(g, "ny", grid.ny);
    write_int_attr(g, "nz", grid.nz);
    write_double_attr(g, "h", {grid.h});
    write_double_attr(g, "hy", {grid.hy});
    write_double_attr(g, "origin", {0.0, 0.0, 0.0});

    H5::Group f = m.file.createGroup("/frames");
    const hsize_t nz = grid.nz, ny = grid.ny, nx = grid.nx;
    m.time = create_series(f, "time", H5::PredType::IEEE_F64LE, {}, false);
    m.step = create_series(f, "step", H5::PredType::STD_I64LE, {}, false);
    m.phi = create_series(f, "phi", H5::PredType::IEEE_F32LE, {nz, ny, nx}, true);
    m.velocity = create_series(f, "velocity", H5::PredType::IEEE_F32LE, {nz, ny, nx, 3}, true);
    m.stress = create_series(f, "stress", H5::PredType::IEEE_F32LE, {nz, ny, nx, 6}, true);
    m.surface = create_series(f, "surface", H5::PredType::IEEE_F32LE, {nz, ny, nx}, true);
    write_string_attr(m.time, "units", "tau");
    write_string_attr(m.step, "units", "continuum steps");
    write_string_attr(m.phi, "units", "1");
    write_string_attr(m.velocity, "units", "sqrt(g d)");
    write_string_attr(m.velocity, "components", "vx vy vz");
    write_string_attr(m.stress, "units", "m g / d^2");
    write_string_attr(m.stress, "components", "xx yy zz yz xz xy (Cauchy, tensile positive)");
    write_string_attr(m.surface, "units", "d");
    if (particles) {
      VERIFY(particles->max_particles >= 0, "negative particle count");
      m.create_particle_groups(*particles);
    }
    m.file.flush(H5F_SCOPE_GLOBAL);
  });
}

SessionWriter::~SessionWriter() {
  try {
    close();
  } catch (...) {
  }
}

void SessionWriter::append(const FrameView& frame) {
  Impl& m = *impl_;
  VERIFY(m.open, "append() on a closed session");
  const size_t n = m.grid.cells();
  VERIFY(frame.phi.size() == n && frame.surface.size() == n && frame.velocity.size() == 3 * n &&
             frame.stress.size() == 6 * n,
         "frame field sizes do not match the session grid");
  hdf5_guard(m.path, "cannot append a frame", [&] {
    const hsize_t i = m.frames;
    // Fields are converted to float32 here, in one reused buffer (HDF5's own
    // conversion would allocate a buffer per write).
    const auto f32 = [&](std::span<const double> v) {
      m.buffer.assign(v.begin(), v.end());
      return m.buffer.data();
    };
    const auto& flt = H5::PredType::NATIVE_FLOAT;
    append_frame(m.phi, i, f32(frame.phi), flt);
    append_frame(m.velocity, i, f32(frame.velocity), flt);
    append_frame(m.stress, i, f32(frame.stress), flt);
    append_frame(m.surface, i, f32(frame.surface), flt);
    if (m.has_particles) {
      append_frame(m.discharged, i, &frame.discharged, H5::PredType::NATIVE_INT64);
      append_frame(m.particles_in, i, &frame.particles_in, H5::PredType::NATIVE_INT64);
    }
    append_frame(m.step, i, &frame.step, H5::PredType::NATIVE_INT64);
    append_frame(m.time, i, &frame.time, H5::PredType::NATIVE_DOUBLE);
    m.file.flush(H5F_SCOPE_GLOBAL);
  });
  ++m.frames;
}

void SessionWriter::append_particles(double time, int64_t step, const Particles& p) {
  Impl& m = *impl_;
  VERIFY(m.open, "append_particles() on a closed session");
  VERIFY(m.has_particles, "append_particles() on a session without particles");
  const size_t n = p.size(), nmax = static_cast<size_t>(m.max_particles);
  VERIFY(n <= nmax, "more particles than the session's max_particles");
  hdf5_guard(m.path, "cannot append a particle snapshot", [&] {
    const hsize_t s = m.snapshots;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const auto& flt = H5::PredType::NATIVE_FLOAT;
    m.buffer.assign(3 * nmax, nan);
    for (size_t i = 0; i < n; ++i) {
      m.buffer[3 * i] = static_cast<float>(p.x[i]);
      m.buffer[3 * i + 1] = static_cast<float>(p.y[i]);
      m.buffer[3 * i + 2] = static_cast<float>(p.z[i]);
    }
    append_frame(m.position, s, m.buffer.data(), flt);
    m.id_buffer.assign(nmax, -1);
    std::copy(p.id.begin(), p.id.end(), m.id_buffer.begin());
    append_frame(m.id, s, m.id_buffer.data(), H5::PredType::NATIVE_INT64);
    m.buffer.assign(nmax, nan);
    std::copy(p.diameter.begin(), p.diameter.end(), m.buffer.begin());
    append_frame(m.diameter, s, m.buffer.data(), flt);
    append_frame(m.snap_step, s, &step, H5::PredType::NATIVE_INT64);
    append_frame(m.snap_time, s, &time, H5::PredType::NATIVE_DOUBLE);
    m.file.flush(H5F_SCOPE_GLOBAL);
  });
  ++m.snapshots;
}

void SessionWriter::close() {
  Impl& m = *impl_;
  if (!m.open) return;
  m.open = false;
  hdf5_guard(m.path, "cannot close the session file", [&] {
    for (H5::DataSet* ds : m.datasets()) ds->close();
    m.file.close();
  });
}

long SessionWriter::frames() const { return impl_->frames; }
long SessionWriter::snapshots() const { return impl_->snapshots; }
const std::string& SessionWriter::path() const { return impl_->path; }

}  // namespace granflow
