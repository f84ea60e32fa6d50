// Bad mesh files give an InputError naming file:line; failing writes leave nothing behind.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "io_test_support.hpp"

namespace hymesh {
namespace {

using test::TempDir;

struct BadFile {
  const char* name;      // also the file name (with extension)
  const char* text;
  long line;             // line the message must name
  const char* message;   // a piece of the message
};

// Unit square, two triangles, one marker: the good file the SU2 cases break.
//  1 NDIME  2 NELEM  3-4 elements  5 NPOIN  6-9 points  10 NMARK  11 TAG  12 ELEMS  13-16 lines
const BadFile kBadSu2[] = {
    {"empty.su2", "", 1, "empty file"},
    {"blank.su2", "\n% nothing\n\n", 1, "no NDIME"},
    {"truncated_elements.su2", "NDIME= 2\nNELEM= 3\n5 0 1 2\n5 0 2 3\n", 5, "end of file"},
    {"truncated_points.su2", "NDIME= 2\nNELEM= 2\n5 0 1 2\n5 0 2 3\nNPOIN= 4\n0 0\n1 0\n", 8, "end of file"},
    {"nelem_too_large.su2", "NDIME= 2\nNELEM= 3\n5 0 1 2\n5 0 2 3\nNPOIN= 4\n0 0\n1 0\n1 1\n0 1\n", 5,
     "announced 3"},
    {"nelem_too_small.su2", "NDIME= 2\nNELEM= 1\n5 0 1 2\n5 0 2 3\nNPOIN= 4\n0 0\n1 0\n1 1\n0 1\n", 4,
     "expected a keyword"},
    {"npoin_too_small.su2", "NDIME= 2\nNELEM= 2\n5 0 1 2\n5 0 2 3\nNPOIN= 3\n0 0\n1 0\n1 1\n0 1\n", 9,
     "expected a keyword"},
    {"unknown_code.su2", "NDIME= 2\nNELEM= 2\n5 0 1 2\n7 0 2 3\nNPOIN= 4\n0 0\n1 0\n1 1\n0 1\n", 4,
     "unknown element type code 7"},
    {"tet.su2", "NDIME= 2\nNELEM= 1\n10 0 1 2 3\n", 3, "3D element"},
    {"nan.su2", "NDIME= 2\nNELEM= 2\n5 0 1 2\n5 0 2 3\nNPOIN= 4\n0 0\n1 nan\n1 1\n0 1\n", 7, "not a finite"},
    {"inf.su2", "NDIME= 2\nNELEM= 2\n5 0 1 2\n5 0 2 3\nNPOIN= 4\n0 0\n1 0\n-inf 1\n0 1\n", 8, "not a finite"},
    {"garbage_coordinate.su2", "NDIME= 2\nNELEM= 2\n5 0 1 2\n5 0 2 3\nNPOIN= 4\n0 0\n1 0\n1 1x\n0 1\n", 8,
     "expected a number"},
    {"index_out_of_range.su2", "NDIME= 2\nNELEM= 2\n5 0 1 2\n5 0 2 4\nNPOIN= 4\n0 0\n1 0\n1 1\n0 1\n", 4,
     "references point 4"},
    {"negative_index.su2", "NDIME= 2\nNELEM= 2\n5 0 1 2\n5 0 -2 3\nNPOIN= 4\n0 0\n1 0\n1 1\n0 1\n", 4,
     "negative"},
    {"repeated_node.su2", "NDIME= 2\nNELEM= 2\n5 0 1 2\n5 0 2 2\nNPOIN= 4\n0 0\n1 0\n1 1\n0 1\n", 4,
     "repeats node 2"},
    {"short_element.su2", "NDIME= 2\nNELEM= 2\n5 0 1 2\n5 0 2\nNPOIN= 4\n0 0\n1 0\n1 1\n0 1\n", 4,
     "needs 3 node ids"},
    {"ndime3.su2", "NDIME= 3\n", 1, "only 2D"},
    {"no_npoin.su2", "NDIME= 2\nNELEM= 2\n5 0 1 2\n5 0 2 3\n", 4, "no NPOIN"},
    {"marker_out_of_range.su2",
     "NDIME= 2\nNELEM= 2\n5 0 1 2\n5 0 2 3\nNPOIN= 4\n0 0\n1 0\n1 1\n0 1\nNMARK= 1\nMARKER_TAG= w\n"
     "MARKER_ELEMS= 4\n3 0 1\n3 1 2\n3 2 3\n3 3 7\n",
     16, "beyond NPOIN"},
    {"marker_not_a_cell_side.su2",
     "NDIME= 2\nNELEM= 2\n5 0 1 2\n5 0 2 3\nNPOIN= 4\n0 0\n1 0\n1 1\n0 1\nNMARK= 1\nMARKER_TAG= w\n"
     "MARKER_ELEMS= 4\n3 0 1\n3 1 3\n3 2 3\n3 3 0\n",
     14, "not a side of any cell"},
    {"marker_truncated.su2",
     "NDIME= 2\nNELEM= 2\n5 0 1 2\n5 0 2 3\nNPOIN= 4\n0 0\n1 0\n1 1\n0 1\nNMARK= 1\nMARKER_TAG= w\n"
     "MARKER_ELEMS= 5\n3 0 1\n3 1 2\n3 2 3\n3 3 0\n",
     17, "end of file"},
    {"marker_wrong_type.su2",
     "NDIME= 2\nNELEM= 2\n5 0 1 2\n5 0 2 3\nNPOIN= 4\n0 0\n1 0\n1 1\n0 1\nNMARK= 1\nMARKER_TAG= w\n"
     "MARKER_ELEMS= 1\n5 0 1 2\n",
     13, "element type 5"},
    {"missing_tag.su2",
     "NDIME= 2\nNELEM= 2\n5 0 1 2\n5 0 2 3\nNPOIN= 4\n0 0\n1 0\n1 1\n0 1\nNMARK= 1\nMARKER_ELEMS= 1\n", 11,
     "expected MARKER_TAG"},
    {"unknown_keyword.su2", "NDIME= 2\nNCELLS= 4\n", 2, "unknown keyword"},
    {"count_not_a_number.su2", "NDIME= 2\nNELEM= lots\n", 2, "expected an integer"},
};

// A unit square of two triangles and a boundary curve, the good file the Gmsh cases break:
//  1-3 format; 4 $Nodes, 5 header, 6 block, 7-10 tags, 11-14 coordinates, 15 $EndNodes;
//  16 $Elements, 17 header, 18 triangle block, 19-20 triangles, 21 line block, 22-25 lines.
std::string gmsh_square(const std::string& coords_line3, const std::string& element2, int type = 2,
                        const std::string& node_header = "1 4 1 4") {
  return "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"               // 1-3
         "$Nodes\n" + node_header + "\n2 1 0 4\n1\n2\n3\n4\n"     // 4-10
         "0 0 0\n1 0 0\n" + coords_line3 + "\n0 1 0\n$EndNodes\n"  // 11-15
         "$Elements\n2 6 1 6\n"                                  // 16-17
         "2 1 " + std::to_string(type) + " 2\n1 1 2 3\n" + element2 + "\n"  // 18-20
         "1 1 1 4\n3 1 2\n4 2 3\n5 3 4\n6 4 1\n$EndElements\n";   // 21-26
}

const std::string kGoodGmsh = gmsh_square("1 1 0", "2 1 3 4");

struct BadGmsh {
  std::string name;
  std::string text;
  long line;
  std::string message;
};

std::vector<BadGmsh> bad_gmsh_files() {
  return {
      {"empty.msh", "", 1, "empty file"},
      {"no_format.msh", "$Nodes\n0 0 0 0\n$EndNodes\n", 1, "does not start with $MeshFormat"},
      {"truncated.msh", kGoodGmsh.substr(0, kGoodGmsh.find("0 1 0\n")), 14, "end of file"},
      {"truncated_elements.msh", kGoodGmsh.substr(0, kGoodGmsh.find("5 3 4")), 24, "end of file"},
      {"nan.msh", gmsh_square("nan 1 0", "2 1 3 4"), 13, "not a finite"},
      {"unknown_type.msh", gmsh_square("1 1 0", "2 1 3 4", 99), 18, "unknown element type code 99"},
      {"second_order.msh", gmsh_square("1 1 0", "2 1 3 4", 9), 18, "second or higher order"},
      {"missing_node.msh", gmsh_square("1 1 0", "2 1 3 9"), 20, "node tag 9"},
      {"short_element.msh", gmsh_square("1 1 0", "2 1 3"), 20, "needs its tag and 3 node tags"},
      {"wrong_node_count.msh", gmsh_square("1 1 0", "2 1 3 4", 2, "1 5 1 5"), 14, "announced 5 nodes"},
      {"too_many_nodes.msh", gmsh_square("1 1 0\n1 1 0", "2 1 3 4"), 15, "expected $EndNodes"},
      {"wrong_element_count.msh",
       [] {
         std::string t = kGoodGmsh;
         t.replace(t.find("2 6 1 6"), 7, "2 7 1 6");
         return t;
       }(),
       25, "announced 7 elements"},
      {"repeated_node.msh", gmsh_square("1 1 0", "2 1 3 3"), 20, "repeats node"},
      {"bad_z.msh", gmsh_square("1 1 0.5", "2 1 3 4"), 13, "planar"},
  };
}

void expect_input_error(const std::filesystem::path& path, long line, const std::string& message) {
  try {
    const MeshData d = read_mesh_file(path);
    ADD_FAILURE() << path << " was accepted (" << d.mesh.num_cells() << " cells)";
  } catch (const InputError& e) {
    const std::string what = e.what();
    const std::string where = path.string() + ":" + std::to_string(line) + ":";
    EXPECT_NE(what.find(where), std::string::npos) << "expected '" << where << "' in: " << what;
    EXPECT_NE(what.find(message), std::string::npos) << "expected '" << message << "' in: " << what;
  }
}

TEST(IoErrors, BadSu2FilesNameFileAndLine) {
  const TempDir dir;
  for (const BadFile& b : kBadSu2) {
    SCOPED_TRACE(b.name);
    expect_input_error(dir.write(b.name, b.text), b.line, b.message);
  }
}

TEST(IoErrors, TheGoodGmshSquareReads) {
  const TempDir dir;
  const MeshData d = read_gmsh(dir.write("good.msh", kGoodGmsh));
  EXPECT_EQ(d.mesh.num_cells(), 2);
  EXPECT_EQ(d.mesh.boundary.size(), 4u);
}

TEST(IoErrors, BadGmshFilesNameFileAndLine) {
  const TempDir dir;
  for (const BadGmsh& b : bad_gmsh_files()) {
    SCOPED_TRACE(b.name);
    expect_input_error(dir.write(b.name, b.text), b.line, b.message);
  }
}

TEST(IoErrors, MissingFileAndUnknownExtension) {
  const TempDir dir;
  EXPECT_THROW(read_mesh_file(dir / "nothing_here.su2"), InputError);
  EXPECT_THROW(read_mesh_file(dir.write("mesh.txt", "x")), InputError);
  EXPECT_THROW(format_from_path("mesh.stl"), InputError);
  EXPECT_THROW(write_mesh_file(dir / "mesh", test::mixed_mesh()), InputError);
  EXPECT_EQ(format_from_path("A.SU2"), MeshFormat::su2);
  EXPECT_EQ(format_from_path("a.msh"), MeshFormat::gmsh);
  EXPECT_EQ(format_from_path("a.xdmf"), MeshFormat::hdf5);
  EXPECT_EQ(format_from_path("a.hdf5"), MeshFormat::hdf5);
  EXPECT_EQ(format_from_path("a.vtu"), MeshFormat::vtu);
  EXPECT_EQ(format_from_path("a.CGNS"), MeshFormat::cgns);
}

// A broken mesh is refused before any file exists, and an older file of the same name survives.
TEST(IoErrors, RefusedWritesLeaveNoFile) {
  const TempDir dir;
  MeshData dangling = test::mixed_mesh();
  dangling.mesh.cell_nodes[5] = 99;  // a cell node that is not a point
  MeshData unmarked = test::mixed_mesh();
  unmarked.mesh.boundary[0].marker = kNoMarker;
  MeshData blank_name = test::mixed_mesh();
  blank_name.mesh.markers[0] = "no wall";
  for (const char* name : {"out.su2", "out.msh"}) {
    SCOPED_TRACE(name);
    for (const MeshData* bad : {&dangling, &unmarked, &blank_name}) {
      EXPECT_THROW(write_mesh_file(dir / name, *bad), InputError);
      EXPECT_EQ(dir.num_entries(), 0u);  // neither the file nor a temporary
    }
  }
  // A good file, then a refused write to the same name: the good file is untouched.
  write_su2(dir / "keep.su2", test::mixed_mesh());
  const auto size = std::filesystem::file_size(dir / "keep.su2");
  EXPECT_THROW(write_su2(dir / "keep.su2", dangling), InputError);
  EXPECT_EQ(std::filesystem::file_size(dir / "keep.su2"), size);
  EXPECT_EQ(dir.num_entries(), 1u);
}

TEST(IoErrors, WriteThatCannotBeRenamedLeavesNoTemporary) {
  const TempDir dir;
  // The final name is a non-empty folder: the temporary is written, the rename fails.
  std::filesystem::create_directories(dir / "busy.msh" / "inside");
  EXPECT_THROW(write_gmsh(dir / "busy.msh", test::mixed_mesh()), InputError);
  EXPECT_EQ(dir.num_entries(), 1u);  // only the folder
  EXPECT_TRUE(std::filesystem::is_directory(dir / "busy.msh"));
  // A folder that does not exist.
  EXPECT_THROW(write_su2(dir / "no" / "such" / "dir.su2", test::mixed_mesh()), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "no"));
}

}  // namespace
}  // namespace hymesh
