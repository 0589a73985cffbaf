#pragma once
// Where a command's files go: a folder (each file written atomically, studies/io/atomic_file.h)
// or memory (the Python front end without `out`: the same bytes, returned instead of written,
// so no temporary folder is ever made and read back).

#include <map>
#include <nlohmann/json.hpp>
#include <string>

namespace famvr::commands {

class OutputFolder {
 public:
  /// Files go into `dir` (created when the first file is written).
  explicit OutputFolder(std::string dir) : dir_(std::move(dir)) {}
  /// Files are kept in memory.
  static OutputFolder InMemory() {
    OutputFolder f("");
    f.in_memory_ = true;
    return f;
  }

  /// Writes `contents` as `name` (a file name, or a path relative to the folder); returns the
  /// path written, or `name` in memory.
  std::string Write(const std::string& name, const std::string& contents);
  /// A file named by its own path (fit's FIT.json, synthesize-characterization's CSV): written
  /// there atomically, or kept in memory under its file name. Returns the path, or the name.
  std::string WriteFile(const std::string& path, const std::string& contents);
  /// A file that another writer has written (or, in memory, would have): kept when the folder is
  /// in memory or keeps copies, nothing otherwise.
  void Record(const std::string& name, const std::string& contents) {
    if (in_memory_ || keep_copies_) files_[name] = contents;
  }
  /// A JSON document, indented by 2, with a final newline.
  std::string WriteJson(const std::string& name, const nlohmann::json& j) { return Write(name, j.dump(2) + "\n"); }

  /// Also keep a copy of every file written (the Python front end returns them without reading
  /// the folder back).
  void KeepCopies() { keep_copies_ = true; }

  bool in_memory() const { return in_memory_; }
  const std::string& dir() const { return dir_; }
  /// The files kept in memory or copied (name -> contents).
  std::map<std::string, std::string>& files() { return files_; }

 private:
  std::string dir_;
  bool in_memory_ = false;
  bool keep_copies_ = false;
  std::map<std::string, std::string> files_;
};

/// run(o, folder) with its files written into `dir`: for callers that run a command where its
/// options say (famvr reproduce's parts), e.g. WriteInto(RunControlMap, options, options.out_dir).
template <typename O>
nlohmann::json WriteInto(nlohmann::json (*run)(const O&, OutputFolder&), const O& o, const std::string& dir) {
  OutputFolder folder(dir);
  return run(o, folder);
}

}  // namespace famvr::commands
