#include "hymesh/case_file.hpp"

#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <toml++/toml.h>

#include "hymesh/error.hpp"
#include "hymesh/text_file.hpp"
#include "hymesh/toml_reader.hpp"

namespace hymesh {

namespace {

// The shared checks plus what only case files need.
struct Reader : TomlReader {
  double non_negative(const toml::table& t, std::string_view key, double fallback) const {
    const double v = number(t, key, fallback);
    if (!(v >= 0.0))
      throw InputError(at(*t.get(key)), fmt::format("'{}' must not be negative, got {}", key, v));
    return v;
  }
  std::optional<std::string> string(const toml::table& t, std::string_view key) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    if (!n->is_string()) throw InputError(at(*n), fmt::format("'{}' must be a string", key));
    std::string s = n->value<std::string>().value();
    if (s.empty()) throw InputError(at(*n), fmt::format("'{}' must not be empty", key));
    return s;
  }
  std::optional<Vec2> pair(const toml::table& t, std::string_view key) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    const toml::array* a = n->as_array();
    if (!a || a->size() != 2 || !(*a)[0].is_number() || !(*a)[1].is_number())
      throw InputError(at(*n), fmt::format("'{}' must be a pair of numbers [x, y]", key));
    const Vec2 v{number_value((*a)[0]), number_value((*a)[1])};
    if (!std::isfinite(v.x) || !std::isfinite(v.y))
      throw InputError(at(*n), fmt::format("'{}' must be finite", key));
    return v;
  }
  Box box(const toml::table& t, std::string_view what) const {
    const auto lo = pair(t, "min"), hi = pair(t, "max");
    if (!lo || !hi)
      throw InputError(at(t), fmt::format("{} needs 'min = [x, y]' and 'max = [x, y]'", what));
    if (!(lo->x < hi->x && lo->y < hi->y))
      throw InputError(at(t), fmt::format("{}: min must be below and left of max", what));
    // Every use of the box (a picture's scale, a spacing box's extent) divides by its sides.
    if (!std::isfinite(hi->x - lo->x) || !std::isfinite(hi->y - lo->y))
      throw InputError(at(t), fmt::format("{}: min [{:g}, {:g}] and max [{:g}, {:g}] are too far apart: "
                                          "the box's sides overflow a double", what, lo->x, lo->y, hi->x, hi->y));
    return {*lo, *hi};
  }
  // An array of tables under `key` (TOML [[key]]); a single table is accepted as one.
  std::vector<const toml::table*> tables(const toml::table& t, std::string_view key) const {
    std::vector<const toml::table*> out;
    const toml::node* n = t.get(key);
    if (!n) return out;
    if (const toml::table* one = n->as_table()) return {one};
    const toml::array* a = n->as_array();
    if (!a) throw InputError(at(*n), fmt::format("'{}' must be a table or [[{}]] tables", key, key));
    for (const toml::node& e : *a) {
      if (!e.is_table()) throw InputError(at(e), fmt::format("each '{}' must be a table", key));
      out.push_back(e.as_table());
    }
    return out;
  }
  const toml::table* table(const toml::table& t, std::string_view key) const {
    const toml::node* n = t.get(key);
    if (!n) return nullptr;
    if (!n->is_table()) throw InputError(at(*n), fmt::format("'{}' must be a table [{}]", key, key));
    return n->as_table();
  }
};

// [viscous]: the ranges are those extrude_layers checks (viscous.cpp), refused here already so
// that the message names the file, line and key.
void read_viscous(const Reader& r, const toml::table& t, ViscousOptions& o) {
  r.allow(t, {"reduction", "aspect_tolerance", "test_vector_factor", "front_clearance",
              "max_layers", "max_layer_step", "fans", "fan_threshold_deg", "fan_max_angle_deg",
              "concave_threshold_deg", "blend_passes", "min_cell_angle_deg", "max_cell_angle_deg",
              "skew_split", "max_skew"},
          "[viscous]");
  // A number in [lo, hi] (open at an end whose flag is set), with the range in the message.
  auto in_range = [&](std::string_view key, double fallback, double lo, bool lo_open, double hi,
                      bool hi_open) {
    const double v = r.number(t, key, fallback);
    const bool ok = (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    if (!ok)
      throw InputError(r.at(*t.get(key)),
                       fmt::format("[viscous] '{}' must be in {}{}, {}{}, got {}", key,
                                   lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]",
                                   v));
    return v;
  };
  auto integer = [&](std::string_view key, int fallback, int lo, int hi) {
    const toml::node* n = t.get(key);
    if (!n) return fallback;
    const auto v = n->value<std::int64_t>();
    if (!n->is_integer() || !v || *v < lo || *v > hi)
      throw InputError(r.at(*n),
                       fmt::format("[viscous] '{}' must be an integer from {} to {}", key, lo, hi));
    return static_cast<int>(*v);
  };
  constexpr double inf = std::numeric_limits<double>::infinity();
  o.reduction = in_range("reduction", o.reduction, 1.0, true, inf, true);
  o.aspect_tolerance = in_range("aspect_tolerance", o.aspect_tolerance, 0.0, false, inf, true);
  o.test_vector_factor = in_range("test_vector_factor", o.test_vector_factor, 1.0, false, inf, true);
  o.front_clearance = in_range("front_clearance", o.front_clearance, 0.0, false, inf, true);
  o.max_layers = integer("max_layers", o.max_layers, 1, 1000);
  o.max_layer_step = integer("max_layer_step", o.max_layer_step, -1, 1000);
  o.fans = r.boolean(t, "fans", o.fans);
  o.fan_threshold_deg = in_range("fan_threshold_deg", o.fan_threshold_deg, 0.0, false, 180.0, true);
  o.fan_max_angle_deg = in_range("fan_max_angle_deg", o.fan_max_angle_deg, 1.0, false, 90.0, false);
  o.concave_threshold_deg =
      in_range("concave_threshold_deg", o.concave_threshold_deg, 0.0, false, 180.0, false);
  o.blend_passes = integer("blend_passes", o.blend_passes, 0, 100);
  o.min_cell_angle_deg =
      in_range("min_cell_angle_deg", o.min_cell_angle_deg, 0.0, false, 90.0, true);
  o.max_cell_angle_deg =
      in_range("max_cell_angle_deg", o.max_cell_angle_deg, 90.0, true, 180.0, false);
  o.skew_split = r.boolean(t, "skew_split", o.skew_split);
  o.max_skew = in_range("max_skew", o.max_skew, 0.0, true, 1.0, true);
}

// One [[body]].
void read_body(const Reader& r, const toml::table& t, Case& c) {
  r.allow(t, {"file", "name", "scale", "rotation", "translation", "boundary", "first_height",
              "growth"},
          "[[body]]");
  CaseBody b;
  const auto f = r.string(t, "file");
  if (!f) throw InputError(r.at(t), "[[body]] needs 'file'");
  b.file = c.dir / *f;
  b.name = r.string(t, "name").value_or(std::filesystem::path(*f).stem().string());
  b.scale = r.positive(t, "scale", 1.0);
  b.rotation_deg = r.number(t, "rotation", 0.0);
  b.translation = r.pair(t, "translation").value_or(Vec2{0.0, 0.0});
  b.boundary = r.string(t, "boundary").value_or("wall");
  b.first_height = r.non_negative(t, "first_height", 0.0);
  b.growth = r.positive(t, "growth", 0.2);
  c.bodies.push_back(std::move(b));
}

// [outer].
void read_outer(const Reader& r, const toml::table& t, Case& c) {
  r.allow(t, {"type", "distance", "segments", "boundary", "left", "right", "bottom", "top",
              "file", "center"},
          "[outer]");
  const std::string type = r.string(t, "type").value_or("circle");
  OuterBoundary& o = c.outer;
  if (type == "circle") o.kind = OuterBoundary::Kind::circle;
  else if (type == "box") o.kind = OuterBoundary::Kind::box;
  else if (type == "file") o.kind = OuterBoundary::Kind::file;
  else
    throw InputError(r.at(*t.get("type")),
                     fmt::format("[outer] type must be circle, box or file, got '{}'", type));
  o.distance = r.positive(t, "distance", 100.0);
  if (t.get("segments")) {
    const double s = r.number(t, "segments", 0.0);
    if (!(s >= 4.0 && s <= 1e7 && s == std::floor(s)))
      throw InputError(r.at(*t.get("segments")), "'segments' must be an integer >= 4");
    o.segments = static_cast<Index>(s);
  }
  o.boundary = r.string(t, "boundary").value_or("farfield");
  o.left = r.string(t, "left").value_or("");
  o.right = r.string(t, "right").value_or("");
  o.bottom = r.string(t, "bottom").value_or("");
  o.top = r.string(t, "top").value_or("");
  o.center = r.pair(t, "center");
  if (auto f = r.string(t, "file")) o.file = c.dir / *f;
  if (o.kind == OuterBoundary::Kind::file && o.file.empty())
    throw InputError(r.at(t), "[outer] type = \"file\" needs 'file'");
}

// One [[spacing_box]].
void read_spacing_box(const Reader& r, const toml::table& t, Case& c) {
  r.allow(t, {"min", "max", "spacing", "angle"}, "[[spacing_box]]");
  SpacingBox s;
  s.region = r.box(t, "[[spacing_box]]");
  const toml::node* sp = t.get("spacing");
  if (!sp) throw InputError(r.at(t), "[[spacing_box]] needs 'spacing' (h or [h_along, h_across])");
  if (sp->is_number()) {
    s.h_along = s.h_across = r.positive(t, "spacing", 1.0);
  } else {
    const Vec2 h = r.pair(t, "spacing").value();
    s.h_along = h.x;
    s.h_across = h.y;
    if (!(h.x > 0.0 && h.y > 0.0)) throw InputError(r.at(*sp), "spacings must be positive");
  }
  s.angle_deg = r.number(t, "angle", 0.0);
  c.spacing_boxes.push_back(s);
}

// One [[spacing_mesh]].
void read_spacing_mesh(const Reader& r, const toml::table& t, Case& c) {
  r.allow(t, {"file", "grow_percent", "grow_by"}, "[[spacing_mesh]]");
  MeshSpacingSource m;
  const auto f = r.string(t, "file");
  if (!f) throw InputError(r.at(t), "[[spacing_mesh]] needs 'file'");
  m.file = c.dir / *f;
  m.extent.grow_percent = r.non_negative(t, "grow_percent", 0.0);
  m.extent.grow_by = r.non_negative(t, "grow_by", 0.0);
  c.spacing_meshes.push_back(m);
}

// [mesh].
void read_mesh(const Reader& r, const toml::table& t, Case& c) {
  r.allow(t, {"aspect_ratio_limit", "min_spacing", "max_spacing", "output", "formats",
              "corner_gradation", "anisotropic_gradation", "cross_cell_gradation", "extent",
              "extent_grow_percent", "extent_grow_by", "normal_ratio", "root_margin"},
          "[mesh]");
  CaseMeshOptions& m = c.mesh;
  m.tree.aspect_ratio_limit = r.number(t, "aspect_ratio_limit", 4.0);
  if (const toml::node* n = t.get("aspect_ratio_limit")) check_aspect_ratio_limit(m.tree.aspect_ratio_limit, r.at(*n));
  m.tree.min_spacing = r.non_negative(t, "min_spacing", 0.0);
  if (t.get("max_spacing")) m.tree.max_spacing = r.positive(t, "max_spacing", 1.0);
  m.tree.corner_gradation = r.boolean(t, "corner_gradation", true);
  m.tree.anisotropic_gradation = r.boolean(t, "anisotropic_gradation", true);
  m.tree.cross_cell_gradation = r.boolean(t, "cross_cell_gradation", true);
  if (auto o = r.string(t, "output")) {
    const auto f = output_form_from_name(*o);
    if (!f)
      throw InputError(r.at(*t.get("output")),
                       fmt::format("'output' must be polygon, mixed or triangles, got '{}'", *o));
    m.output = *f;
  }
  if (const toml::node* n = t.get("formats")) {
    const toml::array* a = n->as_array();
    if (!a) throw InputError(r.at(*n), "'formats' must be an array of strings");
    m.formats.clear();
    for (const toml::node& e : *a) {
      const auto s = e.value<std::string>();
      if (!s || (*s != "h5" && *s != "su2" && *s != "msh" && *s != "vtu"))
        throw InputError(r.at(e), "each format must be one of \"h5\", \"su2\", \"msh\", \"vtu\"");
      m.formats.push_back(*s);
    }
  }
  if (auto e = r.string(t, "extent")) {
    if (*e == "exact") m.segment_metric.extent.kind = ExtentKind::exact;
    else if (*e == "circle") m.segment_metric.extent.kind = ExtentKind::circle;
    else
      throw InputError(r.at(*t.get("extent")),
                       fmt::format("'extent' must be exact or circle, got '{}'", *e));
  }
  m.segment_metric.extent.grow_percent = r.non_negative(t, "extent_grow_percent", 0.0);
  m.segment_metric.extent.grow_by = r.non_negative(t, "extent_grow_by", 0.0);
  m.segment_metric.normal_ratio = r.positive(t, "normal_ratio", 1.0);
  m.root_margin = r.non_negative(t, "root_margin", 0.05);
}

}  // namespace

Case parse_case_settings(std::string_view text, const std::filesystem::path& file,
                         std::span<const CaseOverride> overrides) {
  Reader r{{file.string()}};
  toml::table root;
  try {
    root = toml::parse(text, file.string());
  } catch (const toml::parse_error& e) {
    throw InputError(file_line(file.string(), static_cast<long>(e.source().begin.line)),
                     std::string(e.description()));
  }
  apply_overrides(root, overrides);
  Case c;
  c.file = file;
  c.dir = file.parent_path();
  c.name = file.parent_path().filename().string();
  // [flow] and [adapt] belong to the solver's and the adaptation loop's readers, which check
  // their own keys; one case.toml can then hold a whole case.
  r.allow(root, {"name", "chord", "body", "outer", "spacing_box", "spacing_mesh", "mesh", "zoom",
                 "viscous", "flow", "adapt"},
          "the case file");
  if (auto s = r.string(root, "name")) c.name = *s;
  if (root.get("chord")) c.chord = r.positive(root, "chord", 1.0);

  for (const toml::table* t : r.tables(root, "body")) read_body(r, *t, c);
  if (const toml::table* t = r.table(root, "outer")) read_outer(r, *t, c);

  for (const toml::table* t : r.tables(root, "spacing_box")) read_spacing_box(r, *t, c);
  for (const toml::table* t : r.tables(root, "spacing_mesh")) read_spacing_mesh(r, *t, c);
  if (const toml::table* t = r.table(root, "mesh")) read_mesh(r, *t, c);
  if (const toml::table* t = r.table(root, "viscous")) read_viscous(r, *t, c.viscous);
  Index k = 0;
  for (const toml::table* t : r.tables(root, "zoom")) {
    r.allow(*t, {"name", "min", "max"}, "[[zoom]]");
    ++k;
    c.zoom.push_back({r.string(*t, "name").value_or(fmt::format("zoom{}", k)), r.box(*t, "[[zoom]]")});
  }
  return c;
}

void check_case_domain(const Case& c) {
  // A loop file as outer boundary is a complete domain on its own (a channel such as ramp30);
  // generated circles and boxes only make sense around bodies.
  if (c.bodies.empty() && c.outer.kind != OuterBoundary::Kind::file)
    throw InputError(c.file.string(), "the case has no [[body]] (only an [outer] type = \"file\" domain may have none)");
}

Case parse_case(std::string_view text, const std::filesystem::path& file, std::span<const CaseOverride> overrides) {
  Case c = parse_case_settings(text, file, overrides);
  check_case_domain(c);
  return c;
}

std::filesystem::path case_file_of(const std::filesystem::path& path) {
  return std::filesystem::is_directory(path) ? path / "case.toml" : path;
}

Case read_case(const std::filesystem::path& path) {
  const std::filesystem::path file = case_file_of(path);
  return parse_case(read_text_file(file, "case file"), file);
}

}  // namespace hymesh
