#include "domo/core/data_path.hpp"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace domo {

std::string dataDirectory() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("DOMO_DATA_DIR"); env && *env) {
    if (!fs::is_directory(env)) {
      throw std::runtime_error(std::string("DOMO_DATA_DIR=") + env + " is not a directory");
    }
    return env;
  }
  for (const char* dir : {DOMO_SOURCE_DATA_DIR, DOMO_INSTALL_DATA_DIR}) {
    if (fs::is_directory(dir)) return dir;
  }
  throw std::runtime_error(std::string("libdomo data directory not found: tried ") + DOMO_SOURCE_DATA_DIR + " and " +
                           DOMO_INSTALL_DATA_DIR + "; set DOMO_DATA_DIR");
}

std::string dataPath(const std::string& relative) {
  const std::string path = dataDirectory() + "/" + relative;
  if (!std::filesystem::exists(path)) {
    throw std::runtime_error("libdomo data file not found: " + path);
  }
  return path;
}

}  // namespace domo
