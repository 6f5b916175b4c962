// Locating libdomo's data directory: the override, the directory installed beside the library,
// then (unless disabled) the source tree and the configured install prefix.
#include "domo/core/data_path.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace domo {

namespace {

namespace fs = std::filesystem;

bool isDirectory(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

bool envSet(const char* name) {
  const char* v = std::getenv(name);
  return v && *v && std::string(v) != "0";
}

}  // namespace

std::string libraryDataDirectory() {
  Dl_info info{};
  // the object (shared library, or the program for a static build) that holds this function
  if (dladdr(reinterpret_cast<void*>(&libraryDataDirectory), &info) == 0 || !info.dli_fname || !*info.dli_fname) {
    return {};
  }
  std::error_code ec;
  const fs::path object = fs::canonical(info.dli_fname, ec);
  if (ec) return {};
  return (object.parent_path() / DOMO_LIBDIR_TO_DATA_DIR).lexically_normal().string();
}

std::string dataDirectory() {
  if (const char* env = std::getenv("DOMO_DATA_DIR"); env && *env) {
    if (!isDirectory(env)) {
      throw std::runtime_error(std::string("DOMO_DATA_DIR=") + env + " is not a directory");
    }
    return env;
  }
  std::vector<std::string> tried;
  if (const std::string beside = libraryDataDirectory(); !beside.empty()) {
    if (isDirectory(beside)) return beside;
    tried.push_back(beside);
  }
  const bool fallbacks = !envSet("DOMO_DATA_NO_FALLBACK");
  if (fallbacks) {
    for (const char* dir : {DOMO_SOURCE_DATA_DIR, DOMO_INSTALL_DATA_DIR}) {
      if (isDirectory(dir)) return dir;
      tried.emplace_back(dir);
    }
  }
  std::string list;
  for (const std::string& t : tried) list += (list.empty() ? "" : ", ") + t;
  throw std::runtime_error("libdomo data directory not found: tried " + (list.empty() ? "nothing" : list) +
                           (fallbacks ? ""
                                      : " (DOMO_DATA_NO_FALLBACK is set: the source tree and the configured "
                                        "prefix are not tried)") +
                           "; set DOMO_DATA_DIR");
}

std::string dataPath(const std::string& relative) {
  const std::string path = dataDirectory() + "/" + relative;
  if (!std::filesystem::exists(path)) {
    throw std::runtime_error("libdomo data file not found: " + path);
  }
  return path;
}

}  // namespace domo
