#pragma once
// Locating libdomo's data files (data/domo.urdf, scenes, learned models).
#include <string>

namespace domo {

/// The data directory: $DOMO_DATA_DIR if set, else the source tree's data/ when running from a
/// build tree, else the installed share/domo. Throws std::runtime_error if none exists.
std::string dataDirectory();

/// dataDirectory() + "/" + relative; throws std::runtime_error naming the path if it is missing.
std::string dataPath(const std::string& relative);

}  // namespace domo
