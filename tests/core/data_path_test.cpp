#include "domo/core/data_path.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <stdexcept>

namespace domo {
namespace {

TEST(DataPath, FindsTheSourceDataDirectory) {
  unsetenv("DOMO_DATA_DIR");
  EXPECT_NO_THROW(dataDirectory());
}

TEST(DataPath, MissingFileNamesThePath) {
  unsetenv("DOMO_DATA_DIR");
  try {
    dataPath("no_such_file.xyz");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_file.xyz"), std::string::npos);
  }
}

TEST(DataPath, EnvironmentOverrideMustBeADirectory) {
  setenv("DOMO_DATA_DIR", "/nonexistent/domo-data", 1);
  EXPECT_THROW(dataDirectory(), std::runtime_error);
  unsetenv("DOMO_DATA_DIR");
}

}  // namespace
}  // namespace domo
