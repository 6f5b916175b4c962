#include "domo/core/data_path.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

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

TEST(DataPath, LibraryDirectoryIsBesideTheLoadedLibrary) {
  // libdomo_core is loaded from the build tree here (DOMO_CORE_LIBRARY_DIR, from CMake); the
  // directory looked up beside it is that directory joined with the install's libdir → share/domo.
  const std::filesystem::path expected =
      (std::filesystem::canonical(DOMO_CORE_LIBRARY_DIR) / DOMO_LIBDIR_TO_DATA_DIR).lexically_normal();
  EXPECT_EQ(libraryDataDirectory(), expected.string());
  EXPECT_EQ(expected.filename(), "domo");
  EXPECT_EQ(expected.parent_path().filename(), "share");
}

TEST(DataPath, NoFallbackLeavesTheOverrideAndTheLibraryDirectory) {
  unsetenv("DOMO_DATA_DIR");
  setenv("DOMO_DATA_NO_FALLBACK", "1", 1);
  // In the build tree there is no share/domo beside the library, and the source tree is not tried.
  try {
    dataDirectory();
    ADD_FAILURE() << "expected an exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(libraryDataDirectory()), std::string::npos) << what;
    EXPECT_EQ(what.find(DOMO_SOURCE_DATA_DIR), std::string::npos) << what;
    EXPECT_NE(what.find("DOMO_DATA_NO_FALLBACK"), std::string::npos) << what;
  }
  // The override still works, and "0" means not set.
  setenv("DOMO_DATA_DIR", DOMO_SOURCE_DATA_DIR, 1);
  EXPECT_EQ(dataDirectory(), DOMO_SOURCE_DATA_DIR);
  unsetenv("DOMO_DATA_DIR");
  setenv("DOMO_DATA_NO_FALLBACK", "0", 1);
  EXPECT_EQ(dataDirectory(), DOMO_SOURCE_DATA_DIR);
  unsetenv("DOMO_DATA_NO_FALLBACK");
}

}  // namespace
}  // namespace domo
