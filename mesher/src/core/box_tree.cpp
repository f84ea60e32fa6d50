#include "hymesh/box_tree.hpp"

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <boost/function_output_iterator.hpp>
#include <vector>

namespace hymesh {

namespace {
namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using Point = bg::model::point<double, 2, bg::cs::cartesian>;
using RBox = bg::model::box<Point>;
using Value = std::pair<RBox, Index>;
// Quadratic splits, at most 16 entries a node: as timed in tests/bench/bench_spatial_index.cpp.
using Tree = bgi::rtree<Value, bgi::quadratic<16>>;

RBox to_rbox(const Box& b) { return RBox(Point(b.lo.x, b.lo.y), Point(b.hi.x, b.hi.y)); }
}  // namespace

struct BoxTree::Impl {
  Tree tree;
};

BoxTree::BoxTree() : impl_(std::make_unique<Impl>()) {}
BoxTree::BoxTree(std::span<const Box> boxes) : BoxTree() { build(boxes); }
BoxTree::~BoxTree() = default;
BoxTree::BoxTree(BoxTree&&) noexcept = default;
BoxTree& BoxTree::operator=(BoxTree&&) noexcept = default;

void BoxTree::build(std::span<const Box> boxes) {
  std::vector<Value> values;
  values.reserve(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) values.emplace_back(to_rbox(boxes[i]), static_cast<Index>(i));
  // The packing constructor: a balanced tree in one pass, better than inserting one by one.
  impl_->tree = Tree(values.begin(), values.end());
}

Index BoxTree::size() const { return static_cast<Index>(impl_->tree.size()); }

bool BoxTree::visit_overlapping_impl(const Box& box, bool (*call)(void*, Index), void* visit) const {
  if (box.empty()) return true;
  // The output-iterator query, not qbegin's type-erased iterator (1.6x slower on the segment
  // benchmark); once the visitor stops, the `satisfies` predicate refuses every further item.
  bool go_on = true;
  impl_->tree.query(bgi::intersects(to_rbox(box)) && bgi::satisfies([&](const Value&) { return go_on; }),
                    boost::make_function_output_iterator([&](const Value& v) { go_on = call(visit, v.second); }));
  return go_on;
}

}  // namespace hymesh
