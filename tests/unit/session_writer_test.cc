// SessionWriter: the HDF5 layout of docs/session.md, read back with the plain
// HDF5 API; values land where [T][nz][ny][nx][c] says; a killed writer leaves a
// readable file; HDF5 failures are quiet OutputErrors naming the file; coupled
// sessions add the particle counts per frame and H5MD particle snapshots;
// SessionWriterThread writes the same file from its own thread.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "io/live_sidecar.hh"
#include "io/session_writer.hh"
#include "io/session_writer_thread.hh"
#include "io/xdmf_sidecar.hh"
#include "model/errors.hh"
#include "support/h5_read.hh"
#include "support/forked.hh"
#include "support/temp_dir.hh"

namespace granflow {
namespace {

Grid small_grid() {
  Grid g;
  g.nx = 4;
  g.ny = 2;
  g.nz = 3;
  g.h = 2.5;
  g.hy = 1.25;
  return g;
}

/// Distinct, recognisable values: component c of cell n in frame f.
double value(int f, size_t n, int c, int field) { return field * 1000 + f * 100 + n + 0.1 * c; }

struct Fields {
  std::vector<double> phi, velocity, stress, surface, solid;
};

Fields make_fields(const Grid& g, int f) {
  Fields x;
  for (size_t n = 0; n < g.cells(); ++n) {
    x.phi.push_back(value(f, n, 0, 1));
    x.surface.push_back(value(f, n, 0, 4));
    x.solid.push_back(value(f, n, 0, 5));
    for (int c = 0; c < 3; ++c) x.velocity.push_back(value(f, n, c, 2));
    for (int c = 0; c < 6; ++c) x.stress.push_back(value(f, n, c, 3));
  }
  return x;
}

template <class Writer>
void append(Writer& w, const Grid& g, int f) {
  const Fields x = make_fields(g, f);
  w.append({.time = 0.25 * f, .step = 1000L * f + 7, .phi = x.phi, .velocity = x.velocity, .stress = x.stress,
            .surface = x.surface, .solid = x.solid});
}

TEST(SessionWriter, LayoutShapesAndValues) {
  test::TempDir tmp;
  const std::string path = tmp.file("s.h5");
  const Grid g = small_grid();
  {
    SessionWriter w(path, g, "[scene]\nname = \"t\"\n");
    for (int f = 0; f < 3; ++f) append(w, g, f);
    EXPECT_EQ(w.frames(), 3);
  }

  H5::H5File file(path, H5F_ACC_RDONLY);
  EXPECT_EQ(test::string_attr(file, "format"), "granflow-session");
  EXPECT_EQ(test::string_attr(file.openGroup("/scene"), "toml"), "[scene]\nname = \"t\"\n");
  H5::Group grid = file.openGroup("/grid");
  EXPECT_EQ(test::int_attr(grid, "nx"), 4);
  EXPECT_EQ(test::int_attr(grid, "ny"), 2);
  EXPECT_EQ(test::int_attr(grid, "nz"), 3);
  EXPECT_EQ(test::double_attr(grid, "h"), std::vector<double>{2.5});
  EXPECT_EQ(test::double_attr(grid, "hy"), std::vector<double>{1.25});
  EXPECT_EQ(test::double_attr(grid, "origin"), (std::vector<double>{0, 0, 0}));
  EXPECT_EQ(grid.openAttribute("nx").getTypeClass(), H5T_INTEGER);

  const H5::DataSet time = file.openDataSet("/frames/time"), step = file.openDataSet("/frames/step");
  EXPECT_EQ(test::dims(time), std::vector<hsize_t>{3});
  EXPECT_EQ(test::read_all(time), (std::vector<double>{0, 0.25, 0.5}));
  EXPECT_EQ(time.getDataType().getSize(), 8u);
  EXPECT_EQ(time.getTypeClass(), H5T_FLOAT);
  EXPECT_EQ(test::read_all(step), (std::vector<double>{7, 1007, 2007}));
  EXPECT_EQ(step.getTypeClass(), H5T_INTEGER);
  EXPECT_EQ(step.getDataType().getSize(), 8u);

  struct Expect {
    const char* name;
    int components;  // 0: scalar field, no last dimension
    int field;
  };
  for (const Expect& e : {Expect{"phi", 0, 1}, Expect{"velocity", 3, 2}, Expect{"stress", 6, 3},
                          Expect{"surface", 0, 4}, Expect{"solid", 0, 5}}) {
    SCOPED_TRACE(e.name);
    const H5::DataSet ds = file.openDataSet(std::string("/frames/") + e.name);
    std::vector<hsize_t> shape{3, 3, 2, 4}, chunk{1, 3, 2, 4}, maxd{H5S_UNLIMITED, 3, 2, 4};
    if (e.components) {
      shape.push_back(e.components);
      chunk.push_back(e.components);
      maxd.push_back(e.components);
    }
    EXPECT_EQ(test::dims(ds), shape);
    EXPECT_EQ(test::chunk_dims(ds), chunk);
    EXPECT_EQ(test::max_dims(ds), maxd);
    EXPECT_TRUE(test::has_deflate(ds));
    EXPECT_EQ(ds.getTypeClass(), H5T_FLOAT);
    EXPECT_EQ(ds.getDataType().getSize(), 4u);

    // Walk the C-order index [f][k][j][i][c] and compare with the cell g.cell(i, j, k).
    const std::vector<double> v = test::read_all(ds);
    const int nc = e.components ? e.components : 1;
    size_t at = 0;
    for (int f = 0; f < 3; ++f)
      for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
          for (int i = 0; i < g.nx; ++i)
            for (int c = 0; c < nc; ++c, ++at)
              ASSERT_FLOAT_EQ(v[at], static_cast<float>(value(f, g.cell(i, j, k), c, e.field)))
                  << "f " << f << " cell " << i << "," << j << "," << k << " c " << c;
  }
}

TEST(SessionWriter, EmptySessionIsReadable) {
  test::TempDir tmp;
  const std::string path = tmp.file("empty.h5");
  SessionWriter(path, small_grid(), "");
  H5::H5File file(path, H5F_ACC_RDONLY);
  EXPECT_EQ(test::dims(file.openDataSet("/frames/phi")), (std::vector<hsize_t>{0, 3, 2, 4}));
}

TEST(SessionWriter, KilledWriterLeavesTheFlushedFrames) {
  test::TempDir tmp;
  const std::string path = tmp.file("killed.h5");
  const Grid g = small_grid();
  ASSERT_EQ(test::run_forked([&] {
              SessionWriter w(path, g, "x");
              append(w, g, 0);
              append(w, g, 1);
              raise(SIGKILL);  // no close, no destructors
              return 0;
            }),
            128 + SIGKILL);

  H5::H5File file(path, H5F_ACC_RDONLY);
  EXPECT_EQ(test::read_all(file.openDataSet("/frames/time")), (std::vector<double>{0, 0.25}));
  const std::vector<double> phi = test::read_all(file.openDataSet("/frames/phi"));
  ASSERT_EQ(phi.size(), 2 * g.cells());
  EXPECT_FLOAT_EQ(phi.back(), static_cast<float>(value(1, g.cells() - 1, 0, 1)));
}

TEST(SessionWriter, ErrorsAreQuietOutputErrorsNamingThePath) {
  testing::internal::CaptureStderr();
  try {
    SessionWriter("/nonexistent-dir/s.h5", small_grid(), "");
    ADD_FAILURE() << "no error";
  } catch (const OutputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("/nonexistent-dir/s.h5: ", 0), 0u) << msg;
    EXPECT_NE(msg.find("No such file"), std::string::npos) << msg;
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");  // HDF5 printed nothing itself
}

TEST(SessionWriter, WrongFieldSizeIsAProgramError) {
  test::TempDir tmp;
  SessionWriter w(tmp.file("s.h5"), small_grid(), "");
  const std::vector<double> short_field(3);
  EXPECT_THROW(w.append({.phi = short_field, .velocity = {}, .stress = {}, .surface = {}, .solid = {}}), std::logic_error);
  EXPECT_EQ(w.frames(), 0);
}

TEST(SessionWriter, AppendAfterCloseIsAProgramError) {
  test::TempDir tmp;
  const Grid g = small_grid();
  SessionWriter w(tmp.file("s.h5"), g, "");
  w.close();
  w.close();  // idempotent
  EXPECT_THROW(append(w, g, 0), std::logic_error);
}

/// `n` particles with recognisable values: particle i of snapshot s.
Particles make_particles(int s, size_t n) {
  Particles p;
  for (size_t i = 0; i < n; ++i) p.add(s + 0.25 * i, 1.5, 10.0 + i, 0.9 + 0.01 * i, 100 + 7 * int64_t(i) + s);
  return p;
}

ParticleRecording recording(int64_t nmax) {
  ParticleRecording r;
  r.max_particles = nmax;
  r.box[0] = 40, r.box[1] = 8, r.box[2] = 50;
  r.author = "tester";
  r.creator_version = "9.9";
  return r;
}

TEST(SessionWriter, CoupledSessionCountsAndH5mdSnapshots) {
  test::TempDir tmp;
  const std::string path = tmp.file("p.h5");
  const Grid g = small_grid();
  const ParticleRecording r = recording(5);
  {
    SessionWriter w(path, g, "", &r);
    const Fields x = make_fields(g, 0);
    for (int f = 0; f < 3; ++f)
      w.append({.time = 0.5 * f, .step = 10L * f, .phi = x.phi, .velocity = x.velocity, .stress = x.stress,
                .surface = x.surface, .solid = {}, .discharged = f, .particles_in = 5 - f});
    w.append_particles(0.0, 0, make_particles(0, 5));
    w.append_particles(1.0, 20, make_particles(1, 3));  // two have left
    EXPECT_EQ(w.snapshots(), 2);
    EXPECT_THROW(w.append_particles(2.0, 30, make_particles(2, 6)), std::logic_error);  // more than Nmax
    EXPECT_EQ(w.snapshots(), 2);
  }

  H5::H5File file(path, H5F_ACC_RDONLY);
  EXPECT_EQ(test::read_all(file.openDataSet("/frames/discharged")), (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(test::read_all(file.openDataSet("/frames/particles_in")), (std::vector<double>{5, 4, 3}));
  EXPECT_EQ(file.openDataSet("/frames/discharged").getTypeClass(), H5T_INTEGER);

  // H5MD: version, author, creator, box.
  H5::Group h5md = file.openGroup("/h5md");
  std::vector<int> version(2);
  h5md.openAttribute("version").read(H5::PredType::NATIVE_INT, version.data());
  EXPECT_EQ(version, (std::vector<int>{1, 1}));
  EXPECT_EQ(test::string_attr(h5md.openGroup("author"), "name"), "tester");
  EXPECT_EQ(test::string_attr(h5md.openGroup("creator"), "name"), "granflow");
  EXPECT_EQ(test::string_attr(h5md.openGroup("creator"), "version"), "9.9");
  H5::Group box = file.openGroup("/particles/all/box");
  EXPECT_EQ(test::int_attr(box, "dimension"), 3);
  EXPECT_EQ(test::read_all(box.openDataSet("edges")), (std::vector<double>{40, 8, 50}));
  H5::Attribute boundary = box.openAttribute("boundary");
  EXPECT_EQ(boundary.getSpace().getSimpleExtentNpoints(), 3);

  // Values: the present rows first, the absent ones NaN / -1.
  const H5::DataSet pos = file.openDataSet("/particles/all/position/value");
  EXPECT_EQ(test::dims(pos), (std::vector<hsize_t>{2, 5, 3}));
  EXPECT_EQ(test::max_dims(pos), (std::vector<hsize_t>{H5S_UNLIMITED, 5, 3}));
  EXPECT_EQ(test::chunk_dims(pos), (std::vector<hsize_t>{1, 5, 3}));
  EXPECT_TRUE(test::has_deflate(pos));
  const std::vector<double> xyz = test::read_all(pos);
  const std::vector<double> id = test::read_all(file.openDataSet("/particles/all/id/value"));
  const std::vector<double> dia = test::read_all(file.openDataSet("/particles/all/diameter/value"));
  for (int s = 0; s < 2; ++s) {
    const Particles p = make_particles(s, s == 0 ? 5 : 3);
    for (size_t i = 0; i < 5; ++i) {
      SCOPED_TRACE(testing::Message() << "snapshot " << s << " row " << i);
      const size_t at = 5 * s + i;
      if (i < p.size()) {
        EXPECT_FLOAT_EQ(xyz[3 * at], float(p.x[i]));
        EXPECT_FLOAT_EQ(xyz[3 * at + 1], float(p.y[i]));
        EXPECT_FLOAT_EQ(xyz[3 * at + 2], float(p.z[i]));
        EXPECT_EQ(id[at], double(p.id[i]));
        EXPECT_FLOAT_EQ(dia[at], float(p.diameter[i]));
      } else {
        for (int c = 0; c < 3; ++c) EXPECT_TRUE(std::isnan(xyz[3 * at + c]));
        EXPECT_EQ(id[at], -1.0);
        EXPECT_TRUE(std::isnan(dia[at]));
      }
    }
  }
  // One step/time pair, seen from every element.
  for (const char* element : {"position", "id", "diameter"}) {
    SCOPED_TRACE(element);
    const std::string base = std::string("/particles/all/") + element;
    EXPECT_EQ(test::read_all(file.openDataSet(base + "/time")), (std::vector<double>{0.0, 1.0}));
    EXPECT_EQ(test::read_all(file.openDataSet(base + "/step")), (std::vector<double>{0, 20}));
  }
}

TEST(SessionWriter, ContinuumSessionHasNoParticleGroups) {
  test::TempDir tmp;
  const std::string path = tmp.file("c.h5");
  {
    SessionWriter w(path, small_grid(), "");
    EXPECT_THROW(w.append_particles(0.0, 0, make_particles(0, 1)), std::logic_error);
  }
  H5::H5File file(path, H5F_ACC_RDONLY);
  EXPECT_FALSE(file.nameExists("/frames/discharged"));
  EXPECT_FALSE(file.nameExists("/frames/particles_in"));
  EXPECT_FALSE(file.nameExists("/h5md"));
  EXPECT_FALSE(file.nameExists("/particles"));
}

TEST(SessionWriter, KilledWriterLeavesTheFlushedSnapshots) {
  test::TempDir tmp;
  const std::string path = tmp.file("killed.h5");
  const Grid g = small_grid();
  ASSERT_EQ(test::run_forked([&] {
              const ParticleRecording r = recording(4);
              SessionWriter w(path, g, "x", &r);
              w.append_particles(0.0, 0, make_particles(0, 4));
              w.append_particles(0.5, 5, make_particles(1, 2));
              raise(SIGKILL);
              return 0;
            }),
            128 + SIGKILL);
  H5::H5File file(path, H5F_ACC_RDONLY);
  EXPECT_EQ(test::read_all(file.openDataSet("/particles/all/position/time")), (std::vector<double>{0, 0.5}));
  EXPECT_EQ(test::dims(file.openDataSet("/particles/all/id/value")), (std::vector<hsize_t>{2, 4}));
}

}  // namespace
}  // namespace granflow

// ---------------------------------------------------------------- granflowd recordings (format 2, SWMR)

namespace granflow {
namespace {

void append_recorded(SessionWriter& w, const Grid& g, int f) {
  const Fields x = make_fields(g, f);
  w.append({.time = 0.25 * f, .step = 1000L * f + 7, .phi = x.phi, .velocity = x.velocity, .stress = x.stress,
            .surface = x.surface, .solid = x.solid},
           0.5 * f + 0.125);
}

TEST(SessionWriterRecording, TablesAttrsAndAReaderThatFollows) {
  test::TempDir tmp;
  const std::string path = tmp.file("rec.h5");
  const Grid g = small_grid();
  RecordingInfo info{.writer = "granflowd", .unit = "north", .bead_diameter = 0.006, .part = 2, .previous = "rec-001.h5"};
  SessionWriter w(path, g, "x", nullptr, &info);
  append_recorded(w, g, 0);

  H5::H5File live(path, H5F_ACC_RDONLY | H5F_ACC_SWMR_READ);  // while the writer has it open
  H5::DataSet time = live.openDataSet("/frames/time");
  EXPECT_EQ(test::dims(time)[0], 1u);

  CommandRecord c;
  c.wall_time = 1.5;
  c.sim_time = 0.75;
  c.source.set(std::string(100, 's'));  // cut to 63 characters
  c.seq = 42;
  c.kind = 2;
  c.push_speed = -0.25;
  c.accepted = 0;
  c.reason.set("outside [0, 2] d");
  w.append(c);
  StatusRecord s;
  s.health.set("lagging");
  s.discharged = 99;
  w.append(s);
  StateRecord b;
  b.orifice_open = 1;
  b.last_rejected_reason.set("no");
  w.append(b);
  append_recorded(w, g, 1);
  append_recorded(w, g, 2);

  ASSERT_GE(H5Drefresh(time.getId()), 0);
  EXPECT_EQ(test::dims(time)[0], 3u);
  EXPECT_EQ(test::read_all(time), (std::vector<double>{0, 0.25, 0.5}));
  H5::DataSet live_commands = live.openDataSet("/commands");
  ASSERT_GE(H5Drefresh(live_commands.getId()), 0);
  EXPECT_EQ(test::dims(live_commands)[0], 1u);
  live.close();
  w.close();

  H5::H5File f(path, H5F_ACC_RDONLY);
  EXPECT_EQ(test::int_attr(f, "format_version"), 2);
  EXPECT_EQ(test::string_attr(f, "writer"), "granflowd");
  EXPECT_EQ(test::string_attr(f, "unit"), "north");
  EXPECT_EQ(test::string_attr(f, "previous"), "rec-001.h5");
  EXPECT_EQ(test::int_attr(f, "part"), 2);
  EXPECT_EQ(test::double_attr(f, "bead_diameter")[0], 0.006);
  EXPECT_EQ(test::read_all(f.openDataSet("/frames/wall_time")), (std::vector<double>{0.125, 0.625, 1.125}));

  // The compound members by name, read with the reader's own types.
  H5::DataSet commands = f.openDataSet("/commands");
  struct Row {
    uint64_t seq;
    char source[64];
    char reason[128];
    double push_speed;
    uint8_t accepted;
  } row{};
  H5::CompType t(sizeof(Row));
  t.insertMember("seq", HOFFSET(Row, seq), H5::PredType::NATIVE_UINT64);
  t.insertMember("source", HOFFSET(Row, source), H5::StrType(H5::PredType::C_S1, 64));
  t.insertMember("reason", HOFFSET(Row, reason), H5::StrType(H5::PredType::C_S1, 128));
  t.insertMember("push_speed", HOFFSET(Row, push_speed), H5::PredType::NATIVE_DOUBLE);
  t.insertMember("accepted", HOFFSET(Row, accepted), H5::PredType::NATIVE_UINT8);
  commands.read(&row, t);
  EXPECT_EQ(row.seq, 42u);
  EXPECT_EQ(std::string(row.source, strnlen(row.source, 64)), std::string(63, 's'));
  EXPECT_EQ(std::string(row.reason), "outside [0, 2] d");
  EXPECT_EQ(row.push_speed, -0.25);
  EXPECT_EQ(row.accepted, 0);
  H5::CompType member_names = commands.getCompType();
  std::vector<std::string> names;
  for (int i = 0; i < member_names.getNmembers(); ++i) names.push_back(member_names.getMemberName(i));
  EXPECT_EQ(names, (std::vector<std::string>{"wall_time", "sim_time", "source", "seq", "kind", "push_speed",
                                             "orifice_width", "accepted", "reason"}));
  EXPECT_EQ(test::dims(f.openDataSet("/status"))[0], 1u);
  EXPECT_EQ(test::dims(f.openDataSet("/state"))[0], 1u);
}

TEST(SessionWriterRecording, AbandonedFileKeepsItsFlushedFrames) {
  test::TempDir tmp;
  const std::string path = tmp.file("abandoned.h5");
  const Grid g = small_grid();
  RecordingInfo info;
  {
    SessionWriter w(path, g, "x", nullptr, &info);
    append_recorded(w, g, 0);
    append_recorded(w, g, 1);
    w.abandon();
    EXPECT_THROW(append_recorded(w, g, 2), std::logic_error);
  }  // the destructor writes nothing either
  // The writer's flag is still set (never closed): a SWMR reader opens it as it is.
  H5::H5File f(path, H5F_ACC_RDONLY | H5F_ACC_SWMR_READ);
  EXPECT_EQ(test::read_all(f.openDataSet("/frames/time")), (std::vector<double>{0, 0.25}));
  const std::vector<double> phi = test::read_all(f.openDataSet("/frames/phi"));
  ASSERT_EQ(phi.size(), 2 * g.cells());
  EXPECT_FLOAT_EQ(phi.back(), static_cast<float>(value(1, g.cells() - 1, 0, 1)));
}

TEST(SessionWriterRecording, PlainSessionsCannotTakeRecordingRows) {
  test::TempDir tmp;
  const Grid g = small_grid();
  SessionWriter w(tmp.file("plain.h5"), g, "x");
  EXPECT_THROW(w.append(CommandRecord{}), std::logic_error);
  const Fields x = make_fields(g, 0);
  EXPECT_THROW(w.append({.phi = x.phi, .velocity = x.velocity, .stress = x.stress, .surface = x.surface, .solid = {}}, 1.0),
               std::logic_error);
}


// SessionWriterThread: the same file as the synchronous writer, a failed write
// rethrown in the caller's thread, the queue written at destruction.

/// Frames 0 .. frames-1 (the coupled counts too) and snapshots after every 10th.
template <class Writer>
void write_coupled_session(Writer& w, const Grid& g, int frames) {
  for (int f = 0; f < frames; ++f) {
    const Fields x = make_fields(g, f);
    w.append({.time = 0.25 * f, .step = 1000L * f + 7, .phi = x.phi, .velocity = x.velocity, .stress = x.stress,
              .surface = x.surface, .solid = x.solid, .discharged = f, .particles_in = 50 - f});
    if (f % 10 == 9) w.append_particles(0.25 * f, 1000L * f + 7, make_particles(f, 5 - f / 10));
  }
}

TEST(SessionWriterThread, WritesTheFileTheSynchronousWriterWrites) {
  test::TempDir tmp;
  const Grid g = small_grid();
  const ParticleRecording r = recording(5);
  const std::string direct = tmp.file("direct.h5"), threaded = tmp.file("threaded.h5");
  constexpr int kFrames = 35;  // many more than the queue holds: append() waits for the writer
  {
    SessionWriter w(direct, g, "scene", &r);
    write_coupled_session(w, g, kFrames);
    for (size_t k = 0; k < 3 * SessionWriterThread::kMaxPending; ++k)
      w.append_particles(0.25 * kFrames, 1000L * kFrames + 7, make_particles(0, 5));
  }
  SessionWriterThread w(std::make_unique<SessionWriter>(threaded, g, "scene", &r));
  write_coupled_session(w, g, kFrames);
  // The queue stays bounded while append() runs ahead of the writer.
  for (int f = 0; f < 3 * int(SessionWriterThread::kMaxPending); ++f) {
    ASSERT_LE(w.frames_queued() + w.snapshots_queued() - w.frames() - w.snapshots(),
              long(SessionWriterThread::kMaxPending));
    w.append_particles(0.25 * kFrames, 1000L * kFrames + 7, make_particles(0, 5));  // the largest item
  }
  EXPECT_EQ(w.frames_queued(), kFrames);
  EXPECT_EQ(w.snapshots_queued(), 3 + 3 * int(SessionWriterThread::kMaxPending));
  w.close();
  w.close();  // idempotent
  EXPECT_EQ(w.frames(), kFrames);
  EXPECT_EQ(w.snapshots(), 3 + 3 * int(SessionWriterThread::kMaxPending));
  EXPECT_THROW(append(w, g, 0), std::logic_error);  // after close

  H5::H5File a(direct, H5F_ACC_RDONLY), b(threaded, H5F_ACC_RDONLY);
  for (const char* name : {"/frames/time", "/frames/step", "/frames/phi", "/frames/velocity", "/frames/stress",
                           "/frames/surface", "/frames/solid", "/frames/discharged", "/frames/particles_in",
                           "/particles/all/position/value", "/particles/all/id/value",
                           "/particles/all/diameter/value", "/particles/all/position/time"}) {
    SCOPED_TRACE(name);
    const std::vector<double> x = test::read_all(a.openDataSet(name)), y = test::read_all(b.openDataSet(name));
    ASSERT_EQ(x.size(), y.size());
    ASSERT_GT(x.size(), 0u);
    for (size_t i = 0; i < x.size(); ++i) {
      if (std::isnan(x[i]) && std::isnan(y[i])) continue;
      ASSERT_EQ(x[i], y[i]) << "at " << i;
    }
  }
}

TEST(SessionWriterThread, AFailedWriteIsRethrownByTheNextAppendAndByClose) {
  test::TempDir tmp;
  const Grid g = small_grid();
  const std::string path = tmp.file("failed.h5");
  SessionWriterThread w(std::make_unique<SessionWriter>(path, g, ""));
  append(w, g, 0);
  append(w, g, 1);
  const std::vector<double> short_field(3);
  w.append({.phi = short_field, .velocity = {}, .stress = {}, .surface = {}, .solid = {}});  // fails in the writer thread
  // The failure reaches this thread at a later append (once the writer met it) and at close.
  bool thrown = false;
  for (int f = 2; f < 2 + 100 && !thrown; ++f) {
    try {
      append(w, g, f);
    } catch (const std::logic_error&) {
      thrown = true;
    }
  }
  EXPECT_TRUE(thrown) << "no append rethrew the failed write";
  EXPECT_THROW(w.close(), std::logic_error);
  EXPECT_EQ(w.frames(), 2);  // the frames before the failure, and nothing after it
  H5::H5File file(path, H5F_ACC_RDONLY);
  EXPECT_EQ(test::read_all(file.openDataSet("/frames/time")), (std::vector<double>{0, 0.25}));
}

TEST(SessionWriterThread, TheDestructorWritesWhatIsQueued) {
  test::TempDir tmp;
  const Grid g = small_grid();
  const std::string path = tmp.file("queued.h5");
  {
    SessionWriterThread w(std::make_unique<SessionWriter>(path, g, ""));
    for (int f = 0; f < 12; ++f) append(w, g, f);
  }  // no close()
  H5::H5File file(path, H5F_ACC_RDONLY);
  const std::vector<double> time = test::read_all(file.openDataSet("/frames/time"));
  ASSERT_EQ(time.size(), 12u);
  EXPECT_EQ(time.back(), 0.25 * 11);
}


TEST(SessionWriterThread, AnHdf5FailureIsAQuietOutputErrorNamingTheCause) {
  // A file-size limit (RLIMIT_FSIZE, in a child process) makes a flush fail in
  // the writer thread: the error reaches the caller naming the file and the
  // cause, as the synchronous writer's does, with nothing printed by HDF5.
  test::TempDir tmp;
  const Grid g = small_grid();
  const std::string path = tmp.file("limited.h5");
  const int exit_code = test::run_forked([&] {
    std::signal(SIGXFSZ, SIG_IGN);  // the write fails with EFBIG instead
    int code = 1;                   // 1: no OutputError
    try {
      SessionWriter probe(path, g, "");  // the size of an empty session
    } catch (...) {
      return 4;
    }
    const rlimit limit{rlim_t(std::filesystem::file_size(path) + 8192), RLIM_INFINITY};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    auto w = std::make_unique<SessionWriterThread>(std::make_unique<SessionWriter>(path, g, ""));
    testing::internal::CaptureStderr();
    std::string printed;
    try {
      for (int f = 0; f < 100000; ++f) append(*w, g, f);
      w->close();
      printed = testing::internal::GetCapturedStderr();
    } catch (const OutputError& e) {
      printed = testing::internal::GetCapturedStderr();  // up to the error reaching the caller
      const std::string message = e.what();
      code = message.rfind(path + ": ", 0) == 0 && message.find("File too large") != std::string::npos ? 0 : 2;
      if (code) std::fprintf(stdout, "message: %s\n", message.c_str());
    }
    if (code == 0 && !printed.empty()) code = 3, std::fprintf(stdout, "printed: %s\n", printed.c_str());
    return code;
  });
  EXPECT_EQ(exit_code, 0) << "1: no OutputError, 2: wrong message, 3: HDF5 printed, 4: setup, 128 + n: signal n";
}


TEST(SessionWriterThread, BuildsTheSidecarAFinishedSessionWouldGet) {
  // The sidecar built beside the writes (nothing read back) against the one
  // write_xdmf_sidecar() makes from a copy of the finished session: the same
  // XDMF text and the same companion values.
  test::TempDir tmp;
  const Grid g = small_grid();
  const ParticleRecording r = recording(5);
  std::filesystem::create_directories(tmp.file("live")), std::filesystem::create_directories(tmp.file("copy"));
  const std::string live = tmp.file("live/s.h5"), copy = tmp.file("copy/s.h5");
  SidecarLayout layout;
  layout.nx = g.nx, layout.ny = g.ny, layout.nz = g.nz, layout.h = g.h, layout.hy = g.hy;
  layout.particle_rows = r.max_particles;
  SessionWriterThread w(std::make_unique<SessionWriter>(live, g, "scene", &r), layout);
  write_coupled_session(w, g, 25);
  w.close();
  const XdmfSidecar built = w.finish_sidecar();
  EXPECT_THROW(w.finish_sidecar(), std::logic_error);
  EXPECT_EQ(built.frames, 25);
  EXPECT_EQ(built.snapshots, 2);
  std::filesystem::copy_file(live, copy);
  const XdmfSidecar offline = write_xdmf_sidecar(copy);
  const auto text = [](const std::string& path) {
    std::ifstream f(path);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  EXPECT_EQ(text(built.xdmf_path), text(offline.xdmf_path));
  H5::H5File a(built.companion_path, H5F_ACC_RDONLY), b(offline.companion_path, H5F_ACC_RDONLY);
  for (const std::string name : {"/frame_0/speed", "/frame_24/pressure", "/frame_13/velocity", "/frame_7/stress",
                                 "/frame_24/phi", "/frame_3/solid", "/snapshot_1/position", "/snapshot_0/id"}) {
    SCOPED_TRACE(name);
    const std::vector<double> x = test::read_all(a.openDataSet(name)), y = test::read_all(b.openDataSet(name));
    ASSERT_GT(x.size(), 0u);
    EXPECT_EQ(x, y);
  }
}

TEST(LiveSidecar, AFailureDropsTheSidecarAndFinishRethrowsIt) {
  // A frame the builder refuses (fields of the wrong size here) drops the
  // sidecar there and then: its temporary companion is removed, the frames
  // after go nowhere, finish() rethrows that first failure and puts nothing in
  // place. A sidecar that cannot even be started is no exception until finish().
  test::TempDir tmp;
  const Grid g = small_grid();
  LiveSidecar sidecar(tmp.file("s.h5"), session_sidecar_layout(g, nullptr));
  EXPECT_FALSE(std::filesystem::is_empty(tmp.path())) << "no temporary companion while the sidecar is built";
  const Fields x = make_fields(g, 0);
  const FrameView frame{.time = 0, .phi = x.phi, .velocity = x.velocity, .stress = x.stress, .surface = x.surface, .solid = {}};
  sidecar.add_frame(frame);
  FrameView refused = frame;
  refused.velocity = refused.velocity.first(3);
  sidecar.add_frame(refused);
  EXPECT_TRUE(std::filesystem::is_empty(tmp.path())) << "the dropped sidecar left its temporaries";
  sidecar.add_frame(frame);
  try {
    sidecar.finish();
    ADD_FAILURE() << "finish() of a dropped sidecar returned";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("frame fields of the wrong size"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_empty(tmp.path()));
  EXPECT_THROW(sidecar.finish(), std::logic_error);  // once

  LiveSidecar nowhere(tmp.file("no-such-dir/s.h5"), session_sidecar_layout(g, nullptr));
  EXPECT_THROW(nowhere.finish(), OutputError);
}

}  // namespace
}  // namespace granflow
