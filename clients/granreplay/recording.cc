#include "granreplay/recording.hh"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <functional>
#include <optional>

#include <H5Cpp.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "io/hdf5_errors.hh"
#include "model/errors.hh"

namespace granflow::granreplay {

namespace {


bool has_attr(const H5::H5Object& obj, const char* name) { return H5Aexists(obj.getId(), name) > 0; }

/// A string attribute, variable- or fixed-length (v1 writes the former, SWMR files the latter).
std::string string_attr(const H5::H5Object& obj, const char* name) {
  H5::Attribute a = obj.openAttribute(name);
  if (a.getTypeClass() != H5T_STRING) throw DataError(fmt::format("attribute {} is not a string", name));
  std::string value;
  a.read(a.getStrType(), value);
  return std::string(value.c_str());  // fixed-length strings come NUL-padded
}

double double_attr(const H5::H5Object& obj, const char* name) {
  double v = 0;
  obj.openAttribute(name).read(H5::PredType::NATIVE_DOUBLE, &v);
  return v;
}

int int_attr(const H5::H5Object& obj, const char* name) {
  int v = 0;
  obj.openAttribute(name).read(H5::PredType::NATIVE_INT, &v);
  return v;
}

hsize_t length(const H5::DataSet& ds) {
  H5::DataSpace space = ds.getSpace();
  const int rank = space.getSimpleExtentNdims();
  if (rank < 1) return 0;
  std::vector<hsize_t> dims(rank);
  space.getSimpleExtentDims(dims.data());
  return dims[0];
}

/// The first `n` values of a 1-D series, converted to T.
template <class T>
std::vector<T> read_series(const H5::DataSet& ds, hsize_t n, const H5::PredType& mem_type) {
  std::vector<T> v(n);
  if (n == 0) return v;
  H5::DataSpace file = ds.getSpace();
  hsize_t start = 0, count = n;
  file.selectHyperslab(H5S_SELECT_SET, &count, &start);
  H5::DataSpace mem(1, &count);
  ds.read(v.data(), mem_type, mem, file);
  return v;
}

// ---------------------------------------------------------------- compound tables

/// A member of a compound table as this reader wants it in memory.
enum class MemberKind { f64, u64, u8, i32, text };

template <class Row>
struct Member {
  const char* name;
  MemberKind kind;
  std::function<void(Row&, const char*)> set;  ///< stores the member's bytes (native type) into the row
};

constexpr size_t kTextBytes = 256;  ///< room for any fixed-length string of the layout, with its NUL

size_t member_size(MemberKind k) {
  switch (k) {
    case MemberKind::f64: return 8;
    case MemberKind::u64: return 8;
    case MemberKind::u8: return 1;
    case MemberKind::i32: return 4;
    case MemberKind::text: return kTextBytes;
  }
  return 0;
}

H5::DataType member_type(MemberKind k) {
  switch (k) {
    case MemberKind::f64: return H5::PredType::NATIVE_DOUBLE;
    case MemberKind::u64: return H5::PredType::NATIVE_UINT64;
    case MemberKind::u8: return H5::PredType::NATIVE_UINT8;
    case MemberKind::i32: return H5::PredType::NATIVE_INT32;
    case MemberKind::text: {
      H5::StrType t(H5::PredType::C_S1, kTextBytes);
      t.setStrpad(H5T_STR_NULLTERM);
      return t;
    }
  }
  return H5::PredType::NATIVE_DOUBLE;
}

template <class Row>
Member<Row> f64(const char* name, double Row::*field) {
  return {name, MemberKind::f64, [field](Row& r, const char* b) { std::memcpy(&(r.*field), b, 8); }};
}
template <class Row>
Member<Row> u64(const char* name, uint64_t Row::*field) {
  return {name, MemberKind::u64, [field](Row& r, const char* b) { std::memcpy(&(r.*field), b, 8); }};
}
template <class Row>
Member<Row> flag(const char* name, bool Row::*field) {
  return {name, MemberKind::u8, [field](Row& r, const char* b) { r.*field = *b != 0; }};
}
template <class Row>
Member<Row> i32(const char* name, int32_t Row::*field) {
  return {name, MemberKind::i32, [field](Row& r, const char* b) { std::memcpy(&(r.*field), b, 4); }};
}
template <class Row>
Member<Row> text(const char* name, std::string Row::*field) {
  return {name, MemberKind::text, [field](Row& r, const char* b) { r.*field = std::string(b, strnlen(b, kTextBytes)); }};
}

/// All rows of the compound dataset `path`, with the members of `members`
/// that the file has (a member it lacks keeps the Row's default). No
/// dataset: no rows.
template <class Row>
std::vector<Row> read_table(const H5::H5File& file, const char* path, const std::vector<Member<Row>>& members) {
  if (!file.nameExists(path)) return {};
  H5::DataSet ds = file.openDataSet(path);
  if (ds.getTypeClass() != H5T_COMPOUND) throw DataError(fmt::format("{} is not a compound table", path));
  H5::CompType file_type = ds.getCompType();
  std::vector<std::pair<const Member<Row>*, size_t>> present;  // member, offset in a memory row
  size_t row_size = 0;
  for (const auto& m : members) {
    if (H5Tget_member_index(file_type.getId(), m.name) < 0) continue;
    present.emplace_back(&m, row_size);
    row_size += member_size(m.kind);
  }
  clear_hdf5_error();  // the lookups of absent members are not errors
  const hsize_t n = length(ds);
  if (present.empty() || n == 0) return std::vector<Row>(present.empty() ? 0 : n);
  H5::CompType mem(row_size);
  for (const auto& [m, offset] : present) mem.insertMember(m->name, offset, member_type(m->kind));
  std::vector<char> bytes(n * row_size);
  H5::DataSpace space = ds.getSpace();
  hsize_t start = 0, count = n;
  space.selectHyperslab(H5S_SELECT_SET, &count, &start);
  H5::DataSpace mem_space(1, &count);
  ds.read(bytes.data(), mem, mem_space, space);
  std::vector<Row> rows(n);
  for (hsize_t i = 0; i < n; ++i)
    for (const auto& [m, offset] : present) m->set(rows[i], bytes.data() + i * row_size + offset);
  return rows;
}

std::vector<Member<RecordedStatus>> status_members() {
  using S = RecordedStatus;
  return {f64("wall_time", &S::wall_time),
          f64("sim_time", &S::sim_time),
          f64("real_time_factor", &S::real_time_factor),
          f64("tau_per_wall_second", &S::tau_per_wall_second),
          f64("requested_pace", &S::requested_pace),
          u64("continuum_steps", &S::continuum_steps),
          u64("discrete_steps", &S::discrete_steps),
          u64("particles", &S::particles),
          u64("discharged", &S::discharged),
          f64("discharge_rate", &S::discharge_rate),
          u64("field_frames", &S::field_frames),
          u64("field_frames_skipped", &S::field_frames_skipped),
          text("health", &S::health),
          text("health_message", &S::health_message)};
}

std::vector<Member<RecordedState>> state_members() {
  using S = RecordedState;
  return {f64("wall_time", &S::wall_time),
          f64("sim_time", &S::sim_time),
          flag("orifice_open", &S::orifice_open),
          f64("orifice_width", &S::orifice_width),
          f64("push_speed", &S::push_speed),
          f64("plate_height", &S::plate_height),
          flag("has_plate", &S::has_plate),
          flag("paused", &S::paused),
          text("last_accepted_source", &S::last_accepted_source),
          u64("last_accepted_seq", &S::last_accepted_seq),
          text("last_rejected_source", &S::last_rejected_source),
          u64("last_rejected_seq", &S::last_rejected_seq),
          text("last_rejected_reason", &S::last_rejected_reason)};
}

std::vector<Member<RecordedCommand>> command_members() {
  using C = RecordedCommand;
  return {f64("wall_time", &C::wall_time),   f64("sim_time", &C::sim_time), text("source", &C::source),
          u64("seq", &C::seq),               i32("kind", &C::kind),         f64("push_speed", &C::push_speed),
          f64("orifice_width", &C::orifice_width), flag("accepted", &C::accepted), text("reason", &C::reason)};
}

/// Opens `path` read-only; a file a SWMR writer still has open (or was killed
/// while holding) needs SWMR read mode.
H5::H5File open_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw DataError(fmt::format("{}: no such file", path));
  if (fs::is_directory(path, ec)) throw DataError(fmt::format("{}: is a directory, not a session file", path));
  clear_hdf5_error();
  const htri_t hdf5 = H5Fis_hdf5(path.c_str());
  if (hdf5 == 0)
    throw DataError(fmt::format("{}: not an HDF5 file (no HDF5 signature); a session file is what `granflow run "
                                "--out` or `granflowd --record` writes",
                                path));
  if (hdf5 < 0) throw DataError(fmt::format("{}: cannot read the file: {}", path, last_hdf5_error()));
  std::string first_cause;
  for (const unsigned flags : {H5F_ACC_RDONLY, H5F_ACC_RDONLY | H5F_ACC_SWMR_READ}) {
    clear_hdf5_error();
    try {
      return H5::H5File(path, flags);
    } catch (const H5::Exception& e) {
      if (first_cause.empty()) first_cause = last_hdf5_error().empty() ? e.getDetailMsg() : last_hdf5_error();
    }
  }
  if (first_cause.find("truncated file") != std::string::npos)
    throw DataError(fmt::format("{}: truncated HDF5 file: it is shorter than its own header says ({}); it was cut "
                                "off (an interrupted copy or a full disk), not a complete session",
                                path, first_cause));
  throw DataError(fmt::format("{}: cannot open the HDF5 file: {} (a recording whose writer was killed may need "
                              "`h5clear -s {}` first)",
                              path, first_cause, path));
}

}  // namespace

struct Recording::Impl {
  H5::H5File file;
  H5::DataSet phi, velocity, stress, surface;
  std::optional<H5::DataSet> solid;  ///< absent in files written before /frames/solid
};

Recording::Recording(const std::string& path) : impl_(std::make_unique<Impl>()), path_(path) {
  install_hdf5_error_handler();
  impl_->file = open_file(path);
  H5::H5File& file = impl_->file;

  hdf5_read_guard(path, "reading the root attributes", [&] {
    if (!has_attr(file, "format") || string_attr(file, "format") != "granflow-session")
      throw DataError(fmt::format("{}: not a granflow session file (root attribute format is {})", path,
                                  has_attr(file, "format") ? "'" + string_attr(file, "format") + "'" : "missing"));
    if (!has_attr(file, "format_version"))
      throw DataError(fmt::format("{}: no format_version attribute", path));
    format_version_ = int_attr(file, "format_version");
    if (format_version_ != 1 && format_version_ != 2)
      throw DataError(fmt::format("{}: session layout version {}; this granreplay reads versions 1 and 2", path,
                                  format_version_));
    if (has_attr(file, "unit")) unit_ = string_attr(file, "unit");
    if (has_attr(file, "writer")) writer_ = string_attr(file, "writer");
    if (has_attr(file, "bead_diameter")) bead_diameter_ = double_attr(file, "bead_diameter");
    if (has_attr(file, "part")) part_ = int_attr(file, "part");
    if (has_attr(file, "previous")) previous_ = string_attr(file, "previous");
    return 0;
  });

  hdf5_read_guard(path, "reading /scene and /grid", [&] {
    if (file.nameExists("/scene")) {
      H5::Group scene = file.openGroup("/scene");
      if (has_attr(scene, "toml")) scene_toml_ = string_attr(scene, "toml");
    }
    if (!file.nameExists("/grid")) throw DataError(fmt::format("{}: no /grid group", path));
    H5::Group g = file.openGroup("/grid");
    const int nx = int_attr(g, "nx"), ny = int_attr(g, "ny"), nz = int_attr(g, "nz");
    if (nx <= 0 || ny <= 0 || nz <= 0)
      throw DataError(fmt::format("{}: /grid has {} x {} x {} cells", path, nx, ny, nz));
    grid_.nx = static_cast<uint32_t>(nx);
    grid_.ny = static_cast<uint32_t>(ny);
    grid_.nz = static_cast<uint32_t>(nz);
    grid_.h = double_attr(g, "h");
    grid_.hy = double_attr(g, "hy");
    g.openAttribute("origin").read(H5::PredType::NATIVE_DOUBLE, grid_.origin.data());
    return 0;
  });

  hdf5_read_guard(path, "reading /frames", [&] {
    for (const char* name : {"/frames/time", "/frames/step", "/frames/phi", "/frames/velocity", "/frames/stress",
                             "/frames/surface"})
      if (!file.nameExists(name)) throw DataError(fmt::format("{}: no {} dataset", path, name));
    // /frames/time is extended last per frame: its length counts the complete frames.
    H5::DataSet t = file.openDataSet("/frames/time");
    const hsize_t n = length(t);
    time_ = read_series<double>(t, n, H5::PredType::NATIVE_DOUBLE);
    const auto series = [&](const char* name, auto& out, const H5::PredType& type) {
      H5::DataSet ds = file.openDataSet(name);
      if (length(ds) < n)
        throw DataError(fmt::format("{}: {} has {} rows for {} frames", path, name, length(ds), n));
      out = read_series<typename std::decay_t<decltype(out)>::value_type>(ds, n, type);
    };
    series("/frames/step", step_, H5::PredType::NATIVE_INT64);
    if (file.nameExists("/frames/wall_time")) series("/frames/wall_time", wall_time_, H5::PredType::NATIVE_DOUBLE);
    if (file.nameExists("/frames/discharged")) series("/frames/discharged", discharged_, H5::PredType::NATIVE_INT64);
    if (file.nameExists("/frames/particles_in"))
      series("/frames/particles_in", particles_in_, H5::PredType::NATIVE_INT64);
    const auto field = [&](const char* name, hsize_t components) {
      H5::DataSet ds = file.openDataSet(name);
      H5::DataSpace space = ds.getSpace();
      std::vector<hsize_t> want{n, grid_.nz, grid_.ny, grid_.nx};
      if (components) want.push_back(components);
      std::vector<hsize_t> dims(space.getSimpleExtentNdims());
      space.getSimpleExtentDims(dims.data());
      bool ok = dims.size() == want.size() && dims[0] >= n;
      for (size_t i = 1; ok && i < dims.size(); ++i) ok = dims[i] == want[i];
      if (!ok)
        throw DataError(fmt::format("{}: {} has shape [{}], not [{}+] x [{}] for the /grid", path, name,
                                    fmt::join(dims, ", "), n,
                                    fmt::join(std::vector<hsize_t>(want.begin() + 1, want.end()), ", ")));
      return ds;
    };
    impl_->phi = field("/frames/phi", 0);
    impl_->velocity = field("/frames/velocity", 3);
    impl_->stress = field("/frames/stress", 6);
    impl_->surface = field("/frames/surface", 0);
    if (file.nameExists("/frames/solid")) impl_->solid = field("/frames/solid", 0);
    return 0;
  });

  hdf5_read_guard(path, "reading /status, /state and /commands", [&] {
    status_ = read_table(file, "/status", status_members());
    state_ = read_table(file, "/state", state_members());
    has_command_table_ = file.nameExists("/commands");
    commands_ = read_table(file, "/commands", command_members());
    return 0;
  });
}

Recording::~Recording() = default;

void Recording::read_frame(size_t index, granflow::FieldFrame& out, const std::string& unit) const {
  if (index >= frames()) throw DataError(fmt::format("{}: frame {} asked of {} frames", path_, index, frames()));
  out.unit(unit);
  out.step(static_cast<uint64_t>(step_[index]));
  out.sim_time(time_[index]);
  out.nx(grid_.nx);
  out.ny(grid_.ny);
  out.nz(grid_.nz);
  out.h(grid_.h);
  out.hy(grid_.hy);
  out.origin(grid_.origin);
  const auto read = [&](const H5::DataSet& ds, std::vector<float>& to, hsize_t components) {
    std::vector<hsize_t> start{index, 0, 0, 0}, count{1, grid_.nz, grid_.ny, grid_.nx};
    if (components) {
      start.push_back(0);
      count.push_back(components);
    }
    H5::DataSpace file = ds.getSpace();
    file.selectHyperslab(H5S_SELECT_SET, count.data(), start.data());
    to.resize(grid_.cells() * (components ? components : 1));
    const hsize_t n = to.size();
    H5::DataSpace mem(1, &n);
    ds.read(to.data(), H5::PredType::NATIVE_FLOAT, mem, file);
  };
  hdf5_read_guard(path_, fmt::format("reading frame {}", index), [&] {
    read(impl_->phi, out.phi(), 0);
    read(impl_->velocity, out.velocity(), 3);
    read(impl_->stress, out.stress(), 6);
    read(impl_->surface, out.surface(), 0);
    if (impl_->solid) read(*impl_->solid, out.solid(), 0);
    else out.solid().assign(grid_.cells(), 0.0f);  // recorded before the plate's cells were marked
    return 0;
  });
}

}  // namespace granflow::granreplay
