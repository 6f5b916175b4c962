#pragma once
// Internal to domo::body: a cheap scan of URDF text before urdfdom parses it. urdfdom's XML parser
// recurses once per nested element, so a deeply nested document overflows the stack (40 000 levels
// kill the process) or takes seconds; this scan measures the size and the element nesting depth in
// one pass without recursion, and it finds joint cycles (which urdfdom refuses but leaks), so
// RobotModel can refuse such a document with a ModelError.
#include <cstddef>
#include <string>

namespace domo::body::detail {

/// The deepest element nesting of an XML text (the root element is depth 1). Comments, CDATA,
/// processing instructions, <!DOCTYPE ...> and quoted attribute values are skipped; end tags and
/// self-closing tags are honoured. It is not a validator: malformed text gives some depth and is
/// left to the parser. Stops counting once max_depth is exceeded and returns max_depth + 1.
int xmlNestingDepth(const std::string& xml, int max_depth);

/// "" if the <robot>'s joints (their <parent link> → <child link>) form no directed cycle, else
/// the problem naming a link on the cycle. urdfdom refuses such a file too ("No root link found"),
/// but leaks its links, which keep each other alive; refused here first, it never reaches urdfdom.
std::string urdfJointCycle(const std::string& xml);

/// The reason a URDF text is refused before parsing ("" if it is not): larger than max_bytes,
/// nested deeper than max_depth, or joints that form a cycle.
std::string urdfPrescanProblem(const std::string& xml, std::size_t max_bytes, int max_depth);

}  // namespace domo::body::detail
