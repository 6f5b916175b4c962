// The size and nesting-depth scan of URDF text before parsing (urdf_prescan.hpp).
#include "urdf_prescan.hpp"

#include <cstring>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace domo::body::detail {

namespace {

// Position just after the first occurrence of `end` at or after i, or n if there is none.
std::size_t skipPast(const std::string& s, std::size_t i, const char* end) {
  const std::size_t at = s.find(end, i);
  return at == std::string::npos ? s.size() : at + std::strlen(end);
}

// Position just after the '>' that closes the start tag beginning at i; n if none. A quote opens
// an attribute value only after '=' (as in TinyXML, which urdfdom uses: elsewhere a quote is an
// error there, which ends its parse, so counting on past it can only over-estimate the depth).
// self_closing is set when the tag ends with "/>".
std::size_t skipStartTag(const std::string& s, std::size_t i, bool& self_closing) {
  char previous = 0;  // the last character that is not white space
  for (; i < s.size(); ++i) {
    const char c = s[i];
    if ((c == '"' || c == '\'') && previous == '=') {
      const std::size_t close = s.find(c, i + 1);
      if (close == std::string::npos) break;
      i = close;
      previous = c;
      continue;
    }
    if (c == '>') {
      self_closing = previous == '/';
      return i + 1;
    }
    if (c != ' ' && c != '\t' && c != '\n' && c != '\r') previous = c;
  }
  self_closing = false;
  return s.size();
}

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// The element name and the value of attribute `key` ("" if absent) of the start tag in [i, end).
void readStartTag(const std::string& s, std::size_t i, std::size_t end, const char* key, std::string& name,
                  std::string& value) {
  std::size_t j = i;
  while (j < end && !isSpace(s[j]) && s[j] != '/' && s[j] != '>') ++j;
  name = s.substr(i, j - i);
  value.clear();
  while (j < end) {
    while (j < end && isSpace(s[j])) ++j;
    const std::size_t a = j;
    while (j < end && !isSpace(s[j]) && s[j] != '=' && s[j] != '/' && s[j] != '>') ++j;
    const std::string attribute = s.substr(a, j - a);
    while (j < end && isSpace(s[j])) ++j;
    if (j >= end || s[j] != '=') {
      if (j < end) ++j;  // '/', '>' or a stray character
      continue;
    }
    ++j;
    while (j < end && isSpace(s[j])) ++j;
    std::size_t b = j, e = j;
    if (j < end && (s[j] == '"' || s[j] == '\'')) {
      const std::size_t close = s.find(s[j], j + 1);
      b = j + 1;
      e = close == std::string::npos || close > end ? end : close;
      j = e + 1;
    } else {
      while (j < end && !isSpace(s[j]) && s[j] != '/' && s[j] != '>') ++j;
      e = j;
    }
    if (attribute == key) value = s.substr(b, e - b);
  }
}

}  // namespace

std::string urdfJointCycle(const std::string& xml) {
  std::vector<std::string> stack;                            // open elements
  std::map<std::string, std::vector<std::string>> children;  // parent link → child links
  std::string joint_parent, joint_child;
  const auto endJoint = [&] {
    if (!joint_parent.empty() && !joint_child.empty()) children[joint_parent].push_back(joint_child);
    joint_parent.clear();
    joint_child.clear();
  };
  std::size_t i = 0;
  while (i < xml.size()) {
    const std::size_t lt = xml.find('<', i);
    if (lt == std::string::npos) break;
    if (xml.compare(lt, 4, "<!--") == 0) {
      i = skipPast(xml, lt + 4, "-->");
    } else if (xml.compare(lt, 9, "<![CDATA[") == 0) {
      i = skipPast(xml, lt + 9, "]]>");
    } else if (xml.compare(lt, 2, "<?") == 0 || xml.compare(lt, 2, "<!") == 0) {
      i = skipPast(xml, lt + 2, ">");
    } else if (xml.compare(lt, 2, "</") == 0) {
      i = skipPast(xml, lt + 2, ">");
      if (stack.size() == 2 && stack.back() == "joint") endJoint();
      if (!stack.empty()) stack.pop_back();
    } else {
      bool self_closing = false;
      i = skipStartTag(xml, lt + 1, self_closing);
      std::string name, link;
      readStartTag(xml, lt + 1, i, "link", name, link);
      // <robot><joint><parent link=.../><child link=.../></joint></robot>, as urdfdom reads them
      if (stack.size() == 2 && stack[1] == "joint" && stack[0] == "robot") {
        if (name == "parent") joint_parent = link;
        if (name == "child") joint_child = link;
      }
      if (self_closing) {
        if (stack.size() == 1 && name == "joint") endJoint();
      } else {
        stack.push_back(name);
      }
    }
  }
  // A directed cycle of parent → child links (depth-first search, iterative).
  std::set<std::string> done, on_path;
  for (const auto& [start, unused] : children) {
    (void)unused;
    if (done.count(start)) continue;
    std::vector<std::pair<std::string, std::size_t>> path{{start, 0}};
    on_path.insert(start);
    while (!path.empty()) {
      auto& [link, next] = path.back();
      const auto it = children.find(link);
      if (it == children.end() || next >= it->second.size()) {
        on_path.erase(link);
        done.insert(link);
        path.pop_back();
        continue;
      }
      const std::string child = it->second[next++];
      if (on_path.count(child)) return "the joints form a cycle through link '" + child + "' (a URDF is a tree)";
      if (!done.count(child)) {
        on_path.insert(child);
        path.emplace_back(child, 0);
      }
    }
  }
  return {};
}

int xmlNestingDepth(const std::string& xml, int max_depth) {
  int depth = 0, deepest = 0;
  std::size_t i = 0;
  const std::size_t n = xml.size();
  while (i < n) {
    const std::size_t lt = xml.find('<', i);
    if (lt == std::string::npos) break;
    if (xml.compare(lt, 4, "<!--") == 0) {
      i = skipPast(xml, lt + 4, "-->");
    } else if (xml.compare(lt, 9, "<![CDATA[") == 0) {
      i = skipPast(xml, lt + 9, "]]>");
    } else if (xml.compare(lt, 2, "<?") == 0 || xml.compare(lt, 2, "<!") == 0) {
      i = skipPast(xml, lt + 2, ">");  // declarations and <!DOCTYPE ...> end at the first '>'
    } else if (xml.compare(lt, 2, "</") == 0) {
      i = skipPast(xml, lt + 2, ">");
      if (depth > 0) --depth;
    } else {
      bool self_closing = false;
      i = skipStartTag(xml, lt + 1, self_closing);
      const int d = depth + 1;
      if (d > deepest) deepest = d;
      if (deepest > max_depth) return max_depth + 1;
      if (!self_closing) depth = d;
    }
  }
  return deepest;
}

std::string urdfPrescanProblem(const std::string& xml, std::size_t max_bytes, int max_depth) {
  if (xml.size() > max_bytes) {
    return "the document is " + std::to_string(xml.size()) + " bytes, more than the limit of " +
           std::to_string(max_bytes) + " bytes";
  }
  if (xmlNestingDepth(xml, max_depth) > max_depth) {
    return "elements are nested more than " + std::to_string(max_depth) +
           " deep (a robot description needs a handful of levels)";
  }
  return urdfJointCycle(xml);
}

}  // namespace domo::body::detail
