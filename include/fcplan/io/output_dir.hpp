// Writing an output folder all at once: files go into a temporary sibling folder, which replaces
// the final folder only on commit(). A run that fails (or throws) before commit() leaves any
// earlier folder untouched and removes its own temporary folder.
//
// Replacing deletes the old folder as a whole, so only an fcplan output folder (one holding a
// report.json) or an empty one is replaced, and never one that holds an input of the run: any
// other existing folder is refused with an InputError, checked both on construction (before the
// run does its work) and on commit.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace fcplan::io {

class StagedDir {
 public:
  // `inputs`: files the run reads, which must not lie inside the folder it replaces.
  explicit StagedDir(std::filesystem::path final_dir, std::vector<std::filesystem::path> inputs = {});
  // The same checks without making the temporary folder: for a run to refuse an --out before its
  // work, and make the folder only when it has something to write (a run killed meanwhile then
  // leaves nothing behind).
  static void check(std::filesystem::path final_dir, const std::vector<std::filesystem::path>& inputs = {});
  StagedDir(const StagedDir&) = delete;
  StagedDir& operator=(const StagedDir&) = delete;
  ~StagedDir();  // removes the temporary folder unless committed

  // Where to write: a file name inside the temporary folder.
  std::filesystem::path path(const std::string& file_name) const { return tmp_ / file_name; }
  const std::filesystem::path& tmp_dir() const { return tmp_; }
  const std::filesystem::path& final_dir() const { return final_; }

  // Moves the temporary folder into place (an existing final folder is replaced).
  void commit();
  // Moves the temporary folder to `other` instead (for a result that must not replace the final folder).
  void commit_as(const std::filesystem::path& other);

 private:
  StagedDir() = default;
  // Drops a trailing separator; refuses the current folder or one that holds it.
  void normalise();
  // Throws InputError when `target` exists and may not be replaced (see above).
  void check_replaceable(const std::filesystem::path& target) const;

  std::filesystem::path final_, tmp_;
  std::vector<std::filesystem::path> inputs_;
  bool committed_ = false;
};

// Writes `text` to `path` (via a temporary file and a rename); throws InputError naming the path.
void write_text_file(const std::filesystem::path& path, const std::string& text);

}  // namespace fcplan::io
