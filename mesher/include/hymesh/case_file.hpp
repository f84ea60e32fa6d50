#pragma once
// Case files: cases/NAME/case.toml (schema in cases/README.md). A case places bodies read from
// loop files, defines the outer boundary (a generated circle or box at a distance in chords, or a
// loop file), spacing boxes, meshes whose spacing to mimic, the mesh options and the pictures'
// zoom windows. Unknown keys are errors naming the key; paths are relative to the case folder.
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hymesh/background_mesh.hpp"
#include "hymesh/case_override.hpp"
#include "hymesh/geometry.hpp"
#include "hymesh/geometry_io.hpp"
#include "hymesh/metric.hpp"
#include "hymesh/split_tree.hpp"
#include "hymesh/viscous.hpp"

namespace hymesh {

struct CaseBody {
  std::filesystem::path file;  // resolved against the case folder
  std::string name;            // default: the file's stem
  double scale = 1.0;          // about the origin, first
  double rotation_deg = 0.0;   // counter-clockwise about the origin, second (angle of attack
                               // alpha nose-up is rotation = -alpha)
  Vec2 translation{0.0, 0.0};  // last
  std::string boundary = "wall";  // marker of its segments where the file names none
  double first_height = 0.0;   // viscous first-layer height (0: no layers)
  double growth = 0.2;         // viscous growth rate
  // Not a case.toml key: set in memory by the adaptation loop (surface_spacing.hpp). Per point of
  // the file's loop, in file order (closure marker excluded), the factor of the first height and
  // the growth rate at that point's stack (Loop::layer_scale); empty: 1. build_geometry throws InputError when the file
  // holds more than one loop or another number of points.
  std::vector<double> layer_scale;
  // Not a case.toml key either: per point as layer_scale, the factor of the first height alone
  // (Loop::first_height_scale); empty: 1.
  std::vector<double> first_height_scale;
  // Not a case.toml key: the body's loop held in memory, taken instead of reading `file` (which
  // then only names it in messages), so that refined geometry reaches the mesher without a file.
  std::optional<RawLoop> loop;
};

struct OuterBoundary {
  enum class Kind { circle, box, file } kind = Kind::circle;
  double distance = 100.0;     // circle: radius; box: margin around the bodies; in chords
  Index segments = 0;          // circle: segments around (0: 128); box: per side (0: 16)
  std::string boundary = "farfield";
  // box only: per-side markers (empty: `boundary`)
  std::string left, right, bottom, top;
  std::filesystem::path file;  // file: the loop (its third column may name boundaries)
  // Not a case.toml key: with kind file, the loop held in memory instead of reading `file`
  // (which then only names it in messages), as CaseBody::loop.
  std::optional<RawLoop> loop;
  std::optional<Vec2> center;  // circle centre (default: centre of the bodies' box)
};

struct ZoomWindow {
  std::string name;
  Box box;
};

struct MeshSpacingSource {
  std::filesystem::path file;  // a mesh whose cells' implied metrics are sources
  ExtentOptions extent{ExtentKind::exact, 0.0, 0.0};
};

struct CaseMeshOptions {
  SplitTreeOptions tree;
  SegmentMetricOptions segment_metric;
  OutputForm output = OutputForm::polygon;
  std::vector<std::string> formats{"h5"};  // extensions of the mesh files to write
  double root_margin = 0.05;  // the root voxel is the geometry's box grown by this fraction
  // Not a case.toml key: set in memory by the adaptation loop when it merges far-field segments
  // (adapt/surface_spacing.hpp). > root_margin: the root box grows to this margin so that the
  // long merged segments get voxels of their own length beside them (outer_sources caps them at
  // a quarter of the free band), while the outer sources of segments shorter than 4 x the
  // root_margin band still reach only that band (outer_sources' reach), as without it.
  double outer_margin = 0.0;
};

struct Case {
  std::filesystem::path file;  // the case.toml
  std::filesystem::path dir;   // its folder
  std::string name;
  std::optional<double> chord;  // reference length; default: x-extent of all bodies
  std::vector<CaseBody> bodies;
  OuterBoundary outer;
  std::vector<SpacingBox> spacing_boxes;
  std::vector<MeshSpacingSource> spacing_meshes;
  CaseMeshOptions mesh;
  ViscousOptions viscous;  // [viscous]: the layer options shared by all bodies
  std::vector<ZoomWindow> zoom;
};

// `path` is a case folder (holding case.toml) or a .toml file.
Case read_case(const std::filesystem::path& path);
// The case file `path` names: a case folder's case.toml, or `path` itself.
std::filesystem::path case_file_of(const std::filesystem::path& path);
// From text; `file` names it in messages and its folder resolves relative paths. `overrides`
// replace the text's values before any check (case_override.hpp).
Case parse_case(std::string_view text, const std::filesystem::path& file,
                std::span<const CaseOverride> overrides = {});
// The same without the check that the case has a domain (check_case_domain), for a program that
// adds the bodies or the outer loop itself (the Python module).
Case parse_case_settings(std::string_view text, const std::filesystem::path& file,
                         std::span<const CaseOverride> overrides = {});
// InputError naming the case file when it has no body and an outer boundary that needs one (a
// generated circle or box).
void check_case_domain(const Case& c);

// Reads the body files, places them, and makes the outer boundary. Not yet validated: call
// validate_geometry on the result.
Geometry build_geometry(const Case& c);
// The loops of a body, or of an outer boundary of kind file: the one held in memory when set,
// else those of its file.
LoopFile body_loops(const CaseBody& b);
LoopFile outer_loops(const OuterBoundary& o);
// The case with each [[body]] whose file holds several loops replaced by one body per loop,
// named NAME-1, NAME-2, ... in file order, each holding its loop (CaseBody::loop) with the
// [[body]]'s placement, boundary and layers; other bodies as they are. For the adaptation loop,
// which refines each body's single loop. Reads the files (InputError naming file:line); a body
// with per-point factors and several loops is an InputError naming its file.
Case one_loop_per_body(Case c);
// The reference length: c.chord, else the x-extent of the bodies of `g`.
double case_chord(const Case& c, const Geometry& g);

}  // namespace hymesh
