#include "io/session_writer.hh"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include <H5Cpp.h>

#include "io/hdf5_abandon.hh"
#include "io/hdf5_errors.hh"
#include "io/write_journal.hh"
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
void append_frame(H5::DataSet& ds, hsize_t index, const void* data, const H5::DataType& mem) {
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

constexpr hsize_t kTableChunk = 256;  // rows per chunk of /commands, /status, /state

/// A fixed-length, NUL-padded string type of N bytes (N - 1 characters at most).
H5::StrType fixed_string(size_t n) {
  H5::StrType type(H5::PredType::C_S1, n);
  type.setStrpad(H5T_STR_NULLPAD);
  return type;
}

void write_fixed_string_attr(H5::H5Object& obj, const char* name, const std::string& value) {
  const H5::StrType type = fixed_string(std::max<size_t>(1, value.size()));
  std::string padded = value.empty() ? std::string(1, '\0') : value;
  obj.createAttribute(name, type, H5::DataSpace(H5S_SCALAR)).write(type, padded.data());
}

#define GF_MEMBER(type, record, member, h5type) type.insertMember(#member, HOFFSET(record, member), h5type)

H5::CompType command_type() {
  H5::CompType t(sizeof(CommandRecord));
  const auto& f64 = H5::PredType::NATIVE_DOUBLE;
  GF_MEMBER(t, CommandRecord, wall_time, f64);
  GF_MEMBER(t, CommandRecord, sim_time, f64);
  GF_MEMBER(t, CommandRecord, source, fixed_string(64));
  GF_MEMBER(t, CommandRecord, seq, H5::PredType::NATIVE_UINT64);
  GF_MEMBER(t, CommandRecord, kind, H5::PredType::NATIVE_INT32);
  GF_MEMBER(t, CommandRecord, push_speed, f64);
  GF_MEMBER(t, CommandRecord, orifice_width, f64);
  GF_MEMBER(t, CommandRecord, accepted, H5::PredType::NATIVE_UINT8);
  GF_MEMBER(t, CommandRecord, reason, fixed_string(128));
  return t;
}

H5::CompType status_type() {
  H5::CompType t(sizeof(StatusRecord));
  const auto& f64 = H5::PredType::NATIVE_DOUBLE;
  const auto& u64 = H5::PredType::NATIVE_UINT64;
  GF_MEMBER(t, StatusRecord, wall_time, f64);
  GF_MEMBER(t, StatusRecord, sim_time, f64);
  GF_MEMBER(t, StatusRecord, real_time_factor, f64);
  GF_MEMBER(t, StatusRecord, tau_per_wall_second, f64);
  GF_MEMBER(t, StatusRecord, requested_pace, f64);
  GF_MEMBER(t, StatusRecord, continuum_steps, u64);
  GF_MEMBER(t, StatusRecord, discrete_steps, u64);
  GF_MEMBER(t, StatusRecord, particles, u64);
  GF_MEMBER(t, StatusRecord, discharged, u64);
  GF_MEMBER(t, StatusRecord, discharge_rate, f64);
  GF_MEMBER(t, StatusRecord, field_frames, u64);
  GF_MEMBER(t, StatusRecord, field_frames_skipped, u64);
  GF_MEMBER(t, StatusRecord, health, fixed_string(16));
  GF_MEMBER(t, StatusRecord, health_message, fixed_string(128));
  return t;
}

H5::CompType state_type() {
  H5::CompType t(sizeof(StateRecord));
  const auto& f64 = H5::PredType::NATIVE_DOUBLE;
  const auto& u8 = H5::PredType::NATIVE_UINT8;
  GF_MEMBER(t, StateRecord, wall_time, f64);
  GF_MEMBER(t, StateRecord, sim_time, f64);
  GF_MEMBER(t, StateRecord, orifice_open, u8);
  GF_MEMBER(t, StateRecord, orifice_width, f64);
  GF_MEMBER(t, StateRecord, push_speed, f64);
  GF_MEMBER(t, StateRecord, plate_height, f64);
  GF_MEMBER(t, StateRecord, has_plate, u8);
  GF_MEMBER(t, StateRecord, paused, u8);
  GF_MEMBER(t, StateRecord, last_accepted_source, fixed_string(64));
  GF_MEMBER(t, StateRecord, last_accepted_seq, H5::PredType::NATIVE_UINT64);
  GF_MEMBER(t, StateRecord, last_rejected_source, fixed_string(64));
  GF_MEMBER(t, StateRecord, last_rejected_seq, H5::PredType::NATIVE_UINT64);
  GF_MEMBER(t, StateRecord, last_rejected_reason, fixed_string(128));
  return t;
}

#undef GF_MEMBER

/// An empty, extendible table [0] of the compound `mem` (stored packed).
H5::DataSet create_table(H5::H5File& file, const char* name, const H5::CompType& mem) {
  H5::CompType packed(H5Tcopy(mem.getId()));  // a copy: the copy constructor would share mem's type
  packed.pack();
  const hsize_t dims = 0, maxdims = H5S_UNLIMITED, chunk = kTableChunk;
  H5::DSetCreatPropList props;
  props.setChunk(1, &chunk);
  return file.createDataSet(name, packed, H5::DataSpace(1, &dims, &maxdims), props);
}

}  // namespace

struct SessionWriter::Impl {
  std::string path;
  Grid grid;
  /// The session file, on the heap so that abandon() can leak one whose close
  /// failed (its destructor would close it again: io/hdf5_abandon.hh).
  std::unique_ptr<H5::H5File> file_holder = std::make_unique<H5::H5File>();
  H5::H5File& file = *file_holder;
  H5::DataSet time, step, phi, velocity, stress, surface, solid;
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

  // granflowd recordings only (recording):
  bool recording = false;
  H5::DataSet wall_time, commands, status, state;
  H5::CompType command_mem = command_type(), status_mem = status_type(), state_mem = state_type();
  long command_rows = 0, status_rows = 0, state_rows = 0;

  /// Every open dataset (to close them).
  std::vector<H5::DataSet*> datasets() {
    std::vector<H5::DataSet*> all{&time, &step, &phi, &velocity, &stress, &surface, &solid};
    if (recording)
      for (H5::DataSet* ds : {&wall_time, &commands, &status, &state}) all.push_back(ds);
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
                             const ParticleRecording* particles, const RecordingInfo* recording)
    : impl_(std::make_unique<Impl>()) {
  install_hdf5_error_handler();
  impl_->path = path;
  impl_->grid = grid;
  VERIFY(grid.nx > 0 && grid.ny > 0 && grid.nz > 0, "session grid must have cells");
  try {
    hdf5_guard(path, "cannot create the session file", [&] {
      Impl& m = *impl_;
      H5::FileAccPropList access;
      // SWMR needs the 1.10 file format (and so a reader of HDF5 >= 1.10).
      if (recording) access.setLibverBounds(H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
      m.file = H5::H5File(path, H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, access);
      m.open = true;
      write_string_attr(m.file, "format", "granflow-session");
      write_int_attr(m.file, "format_version", recording ? 2 : 1);
      if (recording) {
        m.recording = true;
        write_fixed_string_attr(m.file, "writer", recording->writer);
        write_fixed_string_attr(m.file, "unit", recording->unit);
        write_double_attr(m.file, "bead_diameter", {recording->bead_diameter});
        write_int_attr(m.file, "part", recording->part);
        write_fixed_string_attr(m.file, "previous", recording->previous);
      }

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
      m.solid = create_series(f, "solid", H5::PredType::IEEE_F32LE, {nz, ny, nx}, true);
      write_string_attr(m.time, "units", "tau");
      write_string_attr(m.step, "units", "continuum steps");
      write_string_attr(m.phi, "units", "1");
      write_string_attr(m.velocity, "units", "sqrt(g d)");
      write_string_attr(m.velocity, "components", "vx vy vz");
      write_string_attr(m.stress, "units", "m g / d^2");
      write_string_attr(m.stress, "components", "xx yy zz yz xz xy (Cauchy, tensile positive)");
      write_string_attr(m.surface, "units", "d");
      write_string_attr(m.solid, "units", "1 (fraction of the cell inside the pushed plate)");
      if (recording) {
        m.wall_time = create_series(f, "wall_time", H5::PredType::IEEE_F64LE, {}, false);
        write_string_attr(m.wall_time, "units", "s since the recording started");
        m.commands = create_table(m.file, "/commands", m.command_mem);
        m.status = create_table(m.file, "/status", m.status_mem);
        m.state = create_table(m.file, "/state", m.state_mem);
      }
      if (particles) {
        VERIFY(particles->max_particles >= 0, "negative particle count");
        m.create_particle_groups(*particles);
      }
      m.file.flush(H5F_SCOPE_GLOBAL);
    });
    if (recording) {
      // Everything exists now: from here on the file only grows (SWMR creates nothing).
      hdf5_guard(path, "cannot start SWMR write mode", [&] {
        if (H5Fstart_swmr_write(impl_->file.getId()) < 0) throw H5::FileIException("H5Fstart_swmr_write", "failed");
      });
    }
  } catch (...) {
    abandon();  // a file made but not finished is cut off (io/hdf5_abandon.hh)
    throw;
  }
}

SessionWriter::~SessionWriter() {
  try {
    close();
  } catch (...) {
  }
}

void SessionWriter::append(const FrameView& frame) {
  VERIFY(!impl_->recording, "a recording's frames need their wall time");
  append_frame_with(frame, nullptr);
}

void SessionWriter::append(const FrameView& frame, double wall_time) {
  VERIFY(impl_->recording, "wall time given for a session that is not a recording");
  append_frame_with(frame, &wall_time);
}

void SessionWriter::append_frame_with(const FrameView& frame, const double* wall_time) {
  Impl& m = *impl_;
  VERIFY(m.open, "append() on a closed session");
  const size_t n = m.grid.cells();
  VERIFY(frame.phi.size() == n && frame.surface.size() == n && (frame.solid.empty() || frame.solid.size() == n) &&
             frame.velocity.size() == 3 * n && frame.stress.size() == 6 * n,
         "frame field sizes do not match the session grid");
  write_journal::begin("frame", m.frames + 1, m.path);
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
    if (frame.solid.empty()) m.buffer.assign(n, 0.0f);  // no plate
    append_frame(m.solid, i, frame.solid.empty() ? m.buffer.data() : f32(frame.solid), flt);
    if (m.has_particles) {
      append_frame(m.discharged, i, &frame.discharged, H5::PredType::NATIVE_INT64);
      append_frame(m.particles_in, i, &frame.particles_in, H5::PredType::NATIVE_INT64);
    }
    append_frame(m.step, i, &frame.step, H5::PredType::NATIVE_INT64);
    if (wall_time) {
      // A recording flushes the frame before its time entry, so no reader (nor
      // a file left by SIGKILL) ever has a time whose fields are not on disk.
      append_frame(m.wall_time, i, wall_time, H5::PredType::NATIVE_DOUBLE);
      m.file.flush(H5F_SCOPE_GLOBAL);
    }
    append_frame(m.time, i, &frame.time, H5::PredType::NATIVE_DOUBLE);
    m.file.flush(H5F_SCOPE_GLOBAL);
  });
  ++m.frames;
  write_journal::end("frame", m.frames, m.path);
}

void SessionWriter::append_particles(double time, int64_t step, const Particles& p) {
  Impl& m = *impl_;
  VERIFY(m.open, "append_particles() on a closed session");
  VERIFY(m.has_particles, "append_particles() on a session without particles");
  const size_t n = p.size(), nmax = static_cast<size_t>(m.max_particles);
  VERIFY(n <= nmax, "more particles than the session's max_particles");
  write_journal::begin("snapshot", m.snapshots + 1, m.path);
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
  write_journal::end("snapshot", m.snapshots, m.path);
}

void SessionWriter::append(const CommandRecord& row) {
  Impl& m = *impl_;
  VERIFY(m.open && m.recording, "append(CommandRecord) needs an open recording");
  hdf5_guard(m.path, "cannot append to /commands", [&] { append_frame(m.commands, m.command_rows, &row, m.command_mem); });
  ++m.command_rows;
}

void SessionWriter::append(const StatusRecord& row) {
  Impl& m = *impl_;
  VERIFY(m.open && m.recording, "append(StatusRecord) needs an open recording");
  hdf5_guard(m.path, "cannot append to /status", [&] { append_frame(m.status, m.status_rows, &row, m.status_mem); });
  ++m.status_rows;
}

void SessionWriter::append(const StateRecord& row) {
  Impl& m = *impl_;
  VERIFY(m.open && m.recording, "append(StateRecord) needs an open recording");
  hdf5_guard(m.path, "cannot append to /state", [&] { append_frame(m.state, m.state_rows, &row, m.state_mem); });
  ++m.state_rows;
}

void SessionWriter::flush() {
  Impl& m = *impl_;
  VERIFY(m.open, "flush() on a closed session");
  hdf5_guard(m.path, "cannot flush the session file", [&] { m.file.flush(H5F_SCOPE_GLOBAL); });
}

void SessionWriter::close() {
  Impl& m = *impl_;
  if (!m.open) return;
  m.open = false;
  hdf5_guard(m.path, "cannot close the session file", [&] {
    flush_and_close_hdf5_file(m.file_holder, [&] {
      for (H5::DataSet* ds : m.datasets()) ds->close();
    });
  });
}

void SessionWriter::abandon() {
  Impl& m = *impl_;
  if (!m.open) return;
  m.open = false;
  abandon_hdf5_file(m.file_holder, [&] {
    for (H5::DataSet* ds : m.datasets()) ds->close();
  });
}

long SessionWriter::frames() const { return impl_->frames; }
long SessionWriter::snapshots() const { return impl_->snapshots; }
long SessionWriter::rows(const char* table) const {
  const std::string t = table;
  if (t == "commands") return impl_->command_rows;
  if (t == "status") return impl_->status_rows;
  if (t == "state") return impl_->state_rows;
  VERIFY(false, "no such table");
  return 0;
}
const std::string& SessionWriter::path() const { return impl_->path; }

}  // namespace granflow
