#pragma once
// Locating libdomo's data files (data/domo.urdf, scenes, learned models).
#include <string>

namespace domo {

/// The data directory, the first that exists of:
///   1. $DOMO_DATA_DIR (an override; it must be a directory, else std::runtime_error);
///   2. libraryDataDirectory(): share/domo beside the installed library, wherever the install
///      tree was copied or moved to;
///   3. the source tree's data/ (running from a build tree), then the configured install prefix's
///      share/domo. Setting DOMO_DATA_NO_FALLBACK (to anything but "" or "0") skips these two
///      compiled-in paths, so that a relocated install is shown to work without them.
/// Throws std::runtime_error listing what was tried if none exists.
std::string dataDirectory();

/// <directory of the loaded libdomo_core>/<relative path from the install's libdir to
/// share/domo>, e.g. /opt/domo/lib/../share/domo normalised to /opt/domo/share/domo; empty if the
/// library's path cannot be determined. The directory need not exist (in a build tree it does not).
std::string libraryDataDirectory();

/// dataDirectory() + "/" + relative; throws std::runtime_error naming the path if it is missing.
std::string dataPath(const std::string& relative);

}  // namespace domo
