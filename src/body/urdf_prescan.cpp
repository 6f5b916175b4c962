// The size and nesting-depth scan of URDF text before parsing (urdf_prescan.hpp).
#include "urdf_prescan.hpp"

#include <cstring>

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

}  // namespace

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
  return {};
}

}  // namespace domo::body::detail
