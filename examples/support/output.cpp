#include "support/output.hpp"

#include <stdexcept>
#include <system_error>
#include <utility>
#include <vector>

namespace domo::examples {

namespace fs = std::filesystem;

void createFolder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create the folder " + dir.string() + ": " + ec.message());
  if (!fs::is_directory(dir)) throw std::runtime_error(dir.string() + " exists and is not a folder");
}

OutputDir::OutputDir(fs::path root) : root_(std::move(root)) {
  if (root_.empty()) throw std::runtime_error("no output folder given");
  createFolder(root_);
}

fs::path OutputDir::subdir(const std::string& name, const std::string& clean_extension) const {
  const fs::path dir = root_ / name;
  createFolder(dir);
  if (!clean_extension.empty()) {
    std::vector<fs::path> stale;
    for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
      if (e.is_regular_file() && e.path().extension() == clean_extension) stale.push_back(e.path());
    }
    for (const fs::path& p : stale) {
      std::error_code ec;
      if (!fs::remove(p, ec) && ec) throw std::runtime_error("cannot remove " + p.string() + ": " + ec.message());
    }
  }
  return dir;
}

std::ofstream openForWriting(const fs::path& file) {
  std::ofstream out(file, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  return out;
}

std::ofstream OutputDir::open(const std::string& name) const { return openForWriting(file(name)); }

void OutputDir::writeText(const std::string& name, const std::string& text) const {
  std::ofstream out = open(name);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + file(name).string());
}

}  // namespace domo::examples
