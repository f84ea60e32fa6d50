// Native HDF5 format and its XDMF sidecar: exact round trips, a sidecar that outside readers
// can follow, clean InputErrors for damaged files, and no file left by a refused write.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "mixed_mesh_fixture.hpp"

using namespace hymesh;
using hymesh::testing::mixed_mesh_data;
using hymesh::testing::xml_tags_balanced;

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Same bits, so -0.0 and denormals count and NaN equals itself.
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_identical(const MeshData& a, const MeshData& b) {
  ASSERT_EQ(a.mesh.points.size(), b.mesh.points.size());
  for (std::size_t p = 0; p < a.mesh.points.size(); ++p) {
    EXPECT_TRUE(same_bits(a.mesh.points[p].x, b.mesh.points[p].x)) << "point " << p;
    EXPECT_TRUE(same_bits(a.mesh.points[p].y, b.mesh.points[p].y)) << "point " << p;
  }
  EXPECT_EQ(a.mesh.cell_offsets, b.mesh.cell_offsets);
  EXPECT_EQ(a.mesh.cell_nodes, b.mesh.cell_nodes);
  EXPECT_EQ(a.mesh.cell_region, b.mesh.cell_region);
  ASSERT_EQ(a.mesh.boundary.size(), b.mesh.boundary.size());
  for (std::size_t e = 0; e < a.mesh.boundary.size(); ++e) {
    EXPECT_EQ(a.mesh.boundary[e].a, b.mesh.boundary[e].a) << "edge " << e;
    EXPECT_EQ(a.mesh.boundary[e].b, b.mesh.boundary[e].b) << "edge " << e;
    EXPECT_EQ(a.mesh.boundary[e].marker, b.mesh.boundary[e].marker) << "edge " << e;
  }
  EXPECT_EQ(a.mesh.markers, b.mesh.markers);
  ASSERT_EQ(a.fields.size(), b.fields.size());
  for (std::size_t f = 0; f < a.fields.size(); ++f) {
    EXPECT_EQ(a.fields[f].name, b.fields[f].name);
    EXPECT_EQ(a.fields[f].components, b.fields[f].components);
    ASSERT_EQ(a.fields[f].values.size(), b.fields[f].values.size());
    for (std::size_t k = 0; k < a.fields[f].values.size(); ++k)
      EXPECT_TRUE(same_bits(a.fields[f].values[k], b.fields[f].values[k]))
          << a.fields[f].name << "[" << k << "]: " << a.fields[f].values[k] << " vs " << b.fields[f].values[k];
  }
  EXPECT_EQ(a.metadata, b.metadata);
}

// The message of the InputError that `f` throws ("" if it throws none).
template <class F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Exit code of a Python script run with h5py (the independent HDF5 client), or kNoH5py.
constexpr int kNoH5py = 77;
int run_python(const std::filesystem::path& dir, const std::string& script) {
  const auto file = dir / "script.py";
  std::ofstream(file) << "try:\n    import h5py, numpy as np\nexcept ImportError:\n    raise SystemExit("
                      << kNoH5py << ")\n"
                      << script;
  const int status = std::system(fmt::format("/usr/bin/python3 '{}'", file.string()).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
#define SKIP_WITHOUT_H5PY(rc) \
  if ((rc) == kNoH5py) GTEST_SKIP() << "/usr/bin/python3 with h5py is not available"

class Hdf5Io : public hymesh::testing::ScratchDir {};

}  // namespace

TEST_F(Hdf5Io, RoundTripKeepsEverythingExactly) {
  const MeshData d = mixed_mesh_data();
  write_hdf5(path("mixed.h5"), d);
  EXPECT_EQ(files(), (std::vector<std::string>{"mixed.h5", "mixed.xdmf"}));
  const MeshData back = read_hdf5(path("mixed.h5"));
  expect_identical(d, back);
  // Reading through the sidecar finds the same file.
  expect_identical(d, read_hdf5(path("mixed.xdmf")));
  // And a second generation is the same again (nothing accumulates, e.g. in the metadata).
  write_hdf5(path("again.hdf5"), back);
  expect_identical(d, read_hdf5(path("again.hdf5")));
  EXPECT_TRUE(std::filesystem::exists(path("again.xdmf")));
}

TEST_F(Hdf5Io, NoFieldsNoMetadataNoBoundary) {
  MeshData d;
  for (const Vec2 p : {Vec2{0, 0}, Vec2{1, 0}, Vec2{0, 1}}) d.mesh.add_point(p);
  d.mesh.add_cell({0, 1, 2});
  write_hdf5(path("tri.h5"), d);
  expect_identical(d, read_hdf5(path("tri.h5")));
}

TEST_F(Hdf5Io, LargeStructuredMeshRoundTrips) {
  // 300 x 300 quads, every other one split into two triangles: checks sizes well beyond the
  // hand-made mesh without slowing the suite (about 0.1 s).
  MeshData d;
  const int n = 300;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) d.mesh.add_point({i * 0.01, j * 0.01 + 1e-7 * i});
  const auto id = [n](int i, int j) { return static_cast<Index>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if ((i + j) % 2 == 0) {
        d.mesh.add_cell({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)}, Region::viscous);
      } else {
        d.mesh.add_cell({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        d.mesh.add_cell({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
  mark_open_edges(d.mesh, "farfield");
  CellField rho{"density", 1, {}};
  for (Index c = 0; c < d.mesh.num_cells(); ++c) rho.values.push_back(1.0 + 1e-3 * c);
  d.fields.push_back(rho);
  write_hdf5(path("big.h5"), d);
  expect_identical(d, read_hdf5(path("big.h5")));
  const std::string xdmf = slurp(path("big.xdmf"));
  EXPECT_NE(xdmf.find(fmt::format("NumberOfElements=\"{}\"", d.mesh.num_cells())), std::string::npos);
}

TEST_F(Hdf5Io, SidecarReferencesTheFinalFileAndIsWellFormed) {
  write_hdf5(path("mixed.h5"), mixed_mesh_data());
  const std::string x = slurp(path("mixed.xdmf"));
  std::string problem;
  EXPECT_TRUE(xml_tags_balanced(x, &problem)) << problem << "\n" << x;
  EXPECT_NE(x.find("<Xdmf Version=\"3.0\">"), std::string::npos);
  // Every dataset is named by the h5 file's own name: relative, and not the temporary name.
  EXPECT_EQ(x.find(dir_.string()), std::string::npos);
  EXPECT_EQ(x.find(".tmp"), std::string::npos);
  for (const char* ref : {">mixed.h5:/xdmf/mixed_topology<", ">mixed.h5:/mesh/points<",
                          ">mixed.h5:/mesh/cell_region<", ">mixed.h5:/fields/pressure<",
                          ">mixed.h5:/fields/state<"})
    EXPECT_NE(x.find(ref), std::string::npos) << ref;
  // 5 cells; mixed connectivity 2 x (1 + 3) + (2 + 5) + 2 x (1 + 4) = 25 entries; 10 points.
  EXPECT_NE(x.find("TopologyType=\"Mixed\" NumberOfElements=\"5\""), std::string::npos);
  EXPECT_NE(x.find("<DataItem Dimensions=\"25\" NumberType=\"Int\""), std::string::npos);
  EXPECT_NE(x.find("GeometryType=\"XY\""), std::string::npos);
  EXPECT_NE(x.find("<DataItem Dimensions=\"10 2\" NumberType=\"Float\" Precision=\"8\""), std::string::npos);
  EXPECT_NE(x.find("Name=\"region\" AttributeType=\"Scalar\" Center=\"Cell\""), std::string::npos);
  EXPECT_NE(x.find("Name=\"pressure\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
                   "        <DataItem Dimensions=\"5 1\""),
            std::string::npos);
  // Four components are neither a Scalar nor a (3-component) Vector.
  EXPECT_NE(x.find("Name=\"state\" AttributeType=\"Matrix\" Center=\"Cell\">\n"
                   "        <DataItem Dimensions=\"5 4\""),
            std::string::npos);
}

TEST_F(Hdf5Io, SpecialCharactersInNamesAreEscapedInTheSidecar) {
  MeshData d = mixed_mesh_data();
  d.fields[0].name = "p<&>\"q\"";
  write_hdf5(path("a&b.h5"), d);
  const std::string x = slurp(path("a&b.xdmf"));
  EXPECT_TRUE(xml_tags_balanced(x));
  EXPECT_NE(x.find("Name=\"p&lt;&amp;&gt;&quot;q&quot;\""), std::string::npos);
  EXPECT_NE(x.find(">a&amp;b.h5:/mesh/points<"), std::string::npos);
  expect_identical(d, read_hdf5(path("a&b.xdmf")));
}

TEST_F(Hdf5Io, IndependentClientSeesTheLayoutAndTheMixedCodes) {
  write_hdf5(path("mixed.h5"), mixed_mesh_data());
  const int rc = run_python(dir_, fmt::format(R"(
import h5py, sys
f = h5py.File('{}', 'r')
ok = True
def check(what, got, want):
    global ok
    if got != want:
        print('MISMATCH', what, got, want); ok = False
check('version', int(f.attrs['hymesh_format_version']), 1)
check('case', f.attrs['case'], 'mixed \u00fcnicode')
check('points', f['mesh/points'].shape, (10, 2))
check('points dtype', str(f['mesh/points'].dtype), 'float64')
check('nodes dtype', str(f['mesh/cell_nodes'].dtype), 'int32')
check('boundary', f['mesh/boundary'].shape, (9, 3))
check('markers', [m.decode() if isinstance(m, bytes) else m for m in f['mesh/markers'][()]],
      ['wall', 'outflow \u00fc', 'farfield', 'symmetry'])
check('state', f['fields/state'].shape, (5, 4))
check('mixed', list(f['xdmf/mixed_topology'][()]),
      [4, 0, 1, 7, 4, 0, 7, 6, 3, 5, 1, 2, 4, 8, 7, 5, 2, 3, 5, 4, 5, 4, 5, 9, 8])
sys.exit(0 if ok else 1)
)",
                                                path("mixed.h5").string()));
  SKIP_WITHOUT_H5PY(rc);
  EXPECT_EQ(rc, 0);
}

TEST_F(Hdf5Io, ReadsFilesFromOtherWriters) {
  // h5py writes int64 indices, fixed-length strings, no creation order and no /fields group:
  // all allowed by the layout.
  const int rc = run_python(dir_, fmt::format(R"(
import h5py, numpy as np
with h5py.File('{}', 'w', libver='latest') as f:
    f.attrs['hymesh_format_version'] = np.int64(1)
    f.attrs['zeta'] = np.bytes_('z')
    f.attrs['alpha'] = 'a'
    g = f.create_group('mesh')
    g['points'] = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=np.float32)
    g['cell_offsets'] = np.array([0, 4], dtype=np.int64)
    g['cell_nodes'] = np.array([0, 1, 2, 3], dtype=np.int64)
    g['cell_region'] = np.array([1], dtype=np.uint8)
    g['boundary'] = np.array([[0, 1, 0], [1, 2, 1], [2, 3, 1], [3, 0, 1]], dtype=np.int64)
    g['markers'] = np.array([b'wall', b'farfield'], dtype='S8')
)",
                                                path("foreign.h5").string()));
  SKIP_WITHOUT_H5PY(rc);
  ASSERT_EQ(rc, 0);
  const MeshData d = read_hdf5(path("foreign.h5"));
  EXPECT_EQ(d.mesh.num_cells(), 1);
  EXPECT_EQ(d.mesh.cell_size(0), 4);
  EXPECT_EQ(d.mesh.cell_region[0], Region::viscous);
  EXPECT_EQ(d.mesh.points[2], (Vec2{1, 1}));
  EXPECT_EQ(d.mesh.markers, (std::vector<std::string>{"wall", "farfield"}));
  ASSERT_EQ(d.mesh.boundary.size(), 4u);
  EXPECT_EQ(d.mesh.boundary[3].marker, 1);
  EXPECT_TRUE(d.fields.empty());
  // Without creation order the attributes come back by name.
  EXPECT_EQ(d.metadata, (std::vector<std::pair<std::string, std::string>>{{"alpha", "a"}, {"zeta", "z"}}));
}

TEST_F(Hdf5Io, DamagedFilesGiveInputErrorsNamingFileAndDataset) {
  write_hdf5(path("good.h5"), mixed_mesh_data());
  const std::string bytes = slurp(path("good.h5"));

  const auto write_bytes = [&](const std::string& name, const std::string& content) {
    std::ofstream(path(name), std::ios::binary) << content;
    return path(name);
  };
  const auto truncated = write_bytes("truncated.h5", bytes.substr(0, bytes.size() / 2));
  const auto garbage = write_bytes("garbage.h5", "this is not an HDF5 file\n");
  const auto empty = write_bytes("empty.h5", "");
  ::testing::internal::CaptureStderr();
  for (const auto& p : {truncated, garbage, empty, path("missing.h5")}) {
    const std::string msg = input_error_of([&] { read_hdf5(p); });
    EXPECT_NE(msg.find(p.string()), std::string::npos) << "'" << msg << "' for " << p;
  }
  // HDF5's own error stack is not dumped on the terminal.
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  // A sidecar whose h5 is gone names the h5 it looked for.
  std::filesystem::copy_file(path("good.xdmf"), path("orphan.xdmf"));
  std::filesystem::rename(path("good.h5"), path("moved.h5"));
  const std::string orphan = input_error_of([&] { read_hdf5(path("orphan.xdmf")); });
  EXPECT_NE(orphan.find(path("good.h5").string() + ": no such file (the XDMF sidecar "), std::string::npos) << orphan;
}

TEST_F(Hdf5Io, OnlyFilesWithChecksummedMetadataAreRead) {
  // What write_hdf5 writes: superblock version 2 (byte 8 after the signature), the HDF5 1.8 format.
  write_hdf5(path("new.h5"), mixed_mesh_data());
  const std::string bytes = slurp(path("new.h5"));
  ASSERT_GT(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(0, 4), "\x89HDF");
  EXPECT_EQ(static_cast<int>(bytes[8]), 2);
  // The same layout in the oldest format (h5py's default), which has no metadata checksums.
  const int rc = run_python(dir_, fmt::format(R"(
import h5py, numpy as np
with h5py.File('{}', 'w', libver='earliest') as f:
    f.attrs['hymesh_format_version'] = np.int64(1)
    g = f.create_group('mesh')
    g['points'] = np.array([[0, 0], [1, 0], [0, 1]], dtype=np.float64)
    g['cell_offsets'] = np.array([0, 3], dtype=np.int64)
    g['cell_nodes'] = np.array([0, 1, 2], dtype=np.int64)
    g['cell_region'] = np.array([0], dtype=np.int64)
    g['boundary'] = np.zeros((0, 3), dtype=np.int64)
    g['markers'] = np.array([], dtype='S8')
)",
                                                path("old.h5").string()));
  SKIP_WITHOUT_H5PY(rc);
  ASSERT_EQ(rc, 0);
  const std::string msg = input_error_of([&] { read_hdf5(path("old.h5")); });
  EXPECT_NE(msg.find(path("old.h5").string() + ": HDF5 superblock version 0: the file's metadata has no checksums"),
            std::string::npos)
      << msg;
  // The input libFuzzer found: an old-format file whose damaged link index made HDF5 1.10.8 copy
  // through a null pointer. It is refused before HDF5 opens it.
  const std::string crash = std::string(HYMESH_SOURCE_DIR) +
                            "/tests/fuzz/regressions/hdf5/crash-a38ae6dc08fab0253ddff161a1f478b7c886bcf6";
  EXPECT_NE(input_error_of([&] { read_hdf5(crash); }).find("HDF5 superblock version 0"), std::string::npos);
}

TEST_F(Hdf5Io, InconsistentDatasetsAreNamed) {
  write_hdf5(path("good.h5"), mixed_mesh_data());
  struct Damage {
    const char* name;
    const char* python;  // applied to the open h5py file `f`
    const char* expected;
  };
  const Damage damages[] = {
      {"no_region", "del f['mesh/cell_region']", "dataset /mesh/cell_region is missing"},
      {"no_mesh", "del f['mesh']", "dataset /mesh/points is missing"},
      {"points_3d", "del f['mesh/points']; f['mesh/points'] = np.zeros((10, 3))", "/mesh/points has shape [10][3]"},
      {"points_int", "del f['mesh/points']; f['mesh/points'] = np.zeros((10, 2), dtype=np.int32)",
       "/mesh/points holds non-floating-point"},
      {"node_range", "f['mesh/cell_nodes'][3] = 99", "/mesh/cell_nodes: entry 3 = 99"},
      {"offsets_end", "f['mesh/cell_offsets'][5] = 18", "/mesh/cell_offsets ends at 18"},
      {"small_cell", "f['mesh/cell_offsets'][1] = 2", "cell 0 has 2 nodes"},
      {"region_code", "f['mesh/cell_region'][2] = 7", "cell 2 has unknown region code 7"},
      {"marker_id", "f['mesh/boundary'][4, 2] = 4", "/mesh/boundary: edge 4 has marker id 4"},
      {"nan_point", "f['mesh/points'][6, 1] = np.nan", "point 6 has a non-finite coordinate"},
      {"field_rows", "del f['fields/state']; f['fields/state'] = np.zeros((4, 4))",
       "/fields/state has shape [4][4]; expected [5][components]"},
      {"no_version", "del f.attrs['hymesh_format_version']", "not a hymesh mesh file"},
      {"future", "f.attrs['hymesh_format_version'] = np.int32(2)", "format version 2"},
      {"meta_number", "f.attrs['case'] = 3.5", "attribute 'case' does not hold strings"},
  };
  std::string script = "import shutil\n";
  for (const Damage& d : damages)
    script += fmt::format("shutil.copy('{0}', '{1}')\nwith h5py.File('{1}', 'r+') as f:\n    {2}\n",
                          path("good.h5").string(), path(std::string(d.name) + ".h5").string(), d.python);
  const int rc = run_python(dir_, script);
  SKIP_WITHOUT_H5PY(rc);
  ASSERT_EQ(rc, 0);
  for (const Damage& d : damages) {
    const auto p = path(std::string(d.name) + ".h5");
    const std::string msg = input_error_of([&] { read_hdf5(p); });
    EXPECT_NE(msg.find(p.string()), std::string::npos) << d.name << ": " << msg;
    EXPECT_NE(msg.find(d.expected), std::string::npos) << d.name << ": " << msg;
  }
}

TEST_F(Hdf5Io, RefusedWriteLeavesNoFileAndKeepsTheOldOne) {
  MeshData bad = mixed_mesh_data();
  bad.fields[1].values.pop_back();
  const std::string msg = input_error_of([&] { write_hdf5(path("out.h5"), bad); });
  EXPECT_NE(msg.find("out.h5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'state' has 19 values"), std::string::npos) << msg;
  EXPECT_TRUE(files().empty());

  // A refused write over an existing pair leaves that pair as it was.
  MeshData good = mixed_mesh_data();
  write_hdf5(path("out.h5"), good);
  const std::string xdmf_before = slurp(path("out.xdmf"));
  MeshData renamed = good;
  renamed.fields[0].name = "region";
  EXPECT_NE(input_error_of([&] { write_hdf5(path("out.h5"), renamed); }).find("'region'"), std::string::npos);
  EXPECT_EQ(files(), (std::vector<std::string>{"out.h5", "out.xdmf"}));
  expect_identical(good, read_hdf5(path("out.h5")));
  EXPECT_EQ(slurp(path("out.xdmf")), xdmf_before);

  // A folder that does not exist: an InputError, not an HDF5 stack dump.
  ::testing::internal::CaptureStderr();
  const std::string no_dir = input_error_of([&] { write_hdf5(path("no/such/dir/x.h5"), good); });
  EXPECT_NE(no_dir.find(path("no/such/dir/x.h5").string() + ": cannot write: the folder"), std::string::npos) << no_dir;
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(files(), (std::vector<std::string>{"out.h5", "out.xdmf"}));
}

TEST_F(Hdf5Io, RefusesWhatTheFileCannotCarry) {
  const auto refused = [&](MeshData d, const char* expected) {
    const std::string msg = input_error_of([&] { write_hdf5(path("x.h5"), d); });
    EXPECT_NE(msg.find(expected), std::string::npos) << msg;
    EXPECT_TRUE(files().empty());
  };
  MeshData d = mixed_mesh_data();
  d.fields[0].name = "a/b";
  refused(d, "cannot be an HDF5 dataset name");
  d = mixed_mesh_data();
  d.fields[1].name = "pressure";
  refused(d, "two cell fields are named 'pressure'");
  d = mixed_mesh_data();
  d.metadata.emplace_back("hymesh_format_version", "7");
  refused(d, "reserved");
  d = mixed_mesh_data();
  d.metadata.emplace_back("case", "again");
  refused(d, "'case' appears twice");
  d = mixed_mesh_data();
  d.mesh.cell_nodes[4] = 10;
  refused(d, "cell 1 refers to node 10");
  d = mixed_mesh_data();
  d.mesh.boundary[0].marker = 9;
  refused(d, "boundary edge 0 has marker id 9");
  d = mixed_mesh_data();
  d.mesh.points[3].x = std::nan("");
  refused(d, "point 3 has a non-finite coordinate");
  EXPECT_NE(input_error_of([&] { write_hdf5(path("a:b.h5"), mixed_mesh_data()); }).find("':'"), std::string::npos);
}
