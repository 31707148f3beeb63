#pragma once
// A folder of output files that is replaced only when its new contents are complete: the files are
// written into a fresh staging folder next to the target (`<target>.tmp-<pid>`) and commit() moves
// them into the target, each with one rename. Until commit() the target is untouched, so a run that
// is killed, crashes or fails to write leaves the previous results as they were; after it every
// file the staging folder held is complete in the target.
#include <filesystem>
#include <span>
#include <vector>

namespace fleetform::io {

class StagedFolder {
 public:
  /// Creates the staging folder `<target>.tmp-<pid>` next to `target` (the parent folders are
  /// created if missing; a leftover staging folder of the same name is removed first). `target`
  /// may be relative, end in '/' or be a symlink to a folder (the staging folder is then next to
  /// the folder it points to, on the same file system).
  /// @throws WriteError when target is not a folder, is not writable, is a root folder, or the
  ///         staging folder cannot be created (e.g. its parent is read-only).
  explicit StagedFolder(const std::filesystem::path& target);
  /// Removes the staging folder and everything in it unless commit() succeeded.
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  /// The target as given to the constructor.
  const std::filesystem::path& target() const { return target_; }
  /// Where to write the files (absolute); sub-folders are allowed.
  const std::filesystem::path& staging() const { return staging_; }

  /// Moves every file of the staging folder into the target (creating it and its sub-folders as
  /// needed), each replacing the file of the same name; then removes from the target each path of
  /// `owned` (relative to the target) that the staging folder did not hold, if it is a file or a
  /// symlink. Nothing else in the target is touched. `last` (relative, optional) is moved after the
  /// removals, so that finding the new `last` means the rest of the folder is in place too.
  /// When the target does not exist, the staging folder is renamed to it in one step.
  /// Returns the relative paths of the files moved, sorted.
  /// @throws WriteError when a move or a removal fails (files already moved stay moved).
  /// @pre not committed yet. @throws std::logic_error otherwise.
  std::vector<std::filesystem::path> commit(std::span<const std::filesystem::path> owned,
                                            const std::filesystem::path& last = {});
  bool committed() const { return committed_; }

 private:
  std::filesystem::path target_;    // as given
  std::filesystem::path resolved_;  // absolute, symlinks resolved
  std::filesystem::path staging_;
  bool committed_ = false;
};

}  // namespace fleetform::io
