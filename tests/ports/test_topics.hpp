#pragma once
// Topic names unique to this test process ("p<pid>/<name>"), so that test runs on one machine at the
// same time (other build trees, ctest -j) never hear each other on a DDS domain.
#include <unistd.h>

#include <string>

namespace domo::ports::test {

inline std::string T(const std::string& name) { return "p" + std::to_string(::getpid()) + "/" + name; }

}  // namespace domo::ports::test
