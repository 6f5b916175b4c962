#pragma once
// The output folder of an example program: created once, with a clear error, and the files the
// program writes into it (reports, logs, pictures) opened or written with a clear error too.
#include <filesystem>
#include <fstream>
#include <string>

namespace domo::examples {

class OutputDir {
 public:
  /// Creates `root` and its parents when they do not exist; throws std::runtime_error naming the
  /// folder when it cannot.
  explicit OutputDir(std::filesystem::path root);

  const std::filesystem::path& path() const noexcept { return root_; }
  /// `root / name`.
  std::filesystem::path file(const std::string& name) const { return root_ / name; }

  /// The sub-folder `name`, created. With a `clean_extension` (".png"), the files of that extension
  /// left in it by an earlier run are removed, so that the folder holds only this run's files.
  std::filesystem::path subdir(const std::string& name, const std::string& clean_extension = "") const;

  /// Opens `name` for writing (truncated); throws std::runtime_error naming the file when it cannot.
  std::ofstream open(const std::string& name) const;
  /// Writes the whole of `text` to `name` (a report, a log); throws naming the file when it cannot.
  void writeText(const std::string& name, const std::string& text) const;

 private:
  std::filesystem::path root_;
};

/// Creates the folder `dir` and its parents when they do not exist; throws std::runtime_error naming
/// it when it cannot.
void createFolder(const std::filesystem::path& dir);

/// Opens `file` for writing (truncated, bytes as written); throws std::runtime_error naming the file
/// when it cannot.
std::ofstream openForWriting(const std::filesystem::path& file);

}  // namespace domo::examples
