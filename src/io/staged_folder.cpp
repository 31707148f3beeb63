#include "fleetform/io/staged_folder.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <set>
#include <stdexcept>
#include <string>

#include "fleetform/io/files.hpp"

namespace fleetform::io {
namespace fsys = std::filesystem;

StagedFolder::StagedFolder(const fsys::path& target) : target_(target) {
  std::error_code ec;
  fsys::path p = fsys::absolute(target, ec);
  if (ec) throw WriteError(target, ec.value(), "use as a folder");
  p = p.lexically_normal();
  if (!p.has_filename()) p = p.parent_path();  // "out/run/" names the folder "out/run"
  p = fsys::weakly_canonical(p, ec);
  if (ec) throw WriteError(target, ec.value(), "use as a folder");
  if (!p.has_filename() || p.filename() == "." || p.filename() == "..") {
    throw WriteError(target, EINVAL, "use as an output folder");
  }
  resolved_ = p;

  const fsys::file_status st = fsys::status(resolved_, ec);
  if (fsys::exists(st)) {
    if (!fsys::is_directory(st)) throw WriteError(target, ENOTDIR, "use as an output folder");
    if (::access(resolved_.c_str(), W_OK | X_OK) != 0)
      throw WriteError(target, errno, "write into");
  }
  const fsys::path parent = resolved_.parent_path();
  fsys::create_directories(parent, ec);
  if (ec) throw WriteError(parent, ec.value(), "create folder");
  staging_ = parent / (resolved_.filename().string() + ".tmp-" + std::to_string(::getpid()));
  fsys::remove_all(staging_, ec);  // a leftover of a killed process with the same id
  if (::mkdir(staging_.c_str(), 0777) != 0) throw WriteError(staging_, errno, "create folder");
}

StagedFolder::~StagedFolder() {
  if (committed_) return;
  std::error_code ec;
  fsys::remove_all(staging_, ec);
}

std::vector<fsys::path> StagedFolder::commit(std::span<const fsys::path> owned,
                                             const fsys::path& last) {
  if (committed_) throw std::logic_error("StagedFolder::commit: already committed");
  std::error_code ec;
  std::vector<fsys::path> files;
  for (auto it = fsys::recursive_directory_iterator(staging_, ec);
       !ec && it != fsys::recursive_directory_iterator(); it.increment(ec)) {
    if (!it->is_directory(ec)) files.push_back(it->path().lexically_relative(staging_));
  }
  if (ec) throw WriteError(staging_, ec.value(), "read folder");
  std::sort(files.begin(), files.end());

  // A new folder: one rename makes all of it appear at once.
  if (!fsys::exists(fsys::symlink_status(resolved_, ec))) {
    if (::rename(staging_.c_str(), resolved_.c_str()) == 0) {
      sync_directory(resolved_.parent_path());
      committed_ = true;
      return files;
    }
    if (errno != EEXIST && errno != ENOTEMPTY) {
      throw WriteError(target_, errno, "move " + staging_.string() + " to");
    }
  }

  std::set<fsys::path> touched;  // folders whose entries changed
  auto move = [&](const fsys::path& rel) {
    const fsys::path to = resolved_ / rel;
    std::error_code mkdir_ec;
    fsys::create_directories(to.parent_path(), mkdir_ec);
    if (mkdir_ec) throw WriteError(target_ / rel.parent_path(), mkdir_ec.value(), "create folder");
    if (::rename((staging_ / rel).c_str(), to.c_str()) != 0) {
      throw WriteError(target_ / rel, errno, "replace");
    }
    touched.insert(to.parent_path());
  };
  const fsys::path last_rel = last.lexically_normal();
  bool has_last = false;
  for (const fsys::path& rel : files) {
    if (!last_rel.empty() && rel == last_rel) {
      has_last = true;
      continue;
    }
    move(rel);
  }
  const std::set<fsys::path> produced(files.begin(), files.end());
  for (const fsys::path& name : owned) {
    const fsys::path rel = name.lexically_normal();
    if (rel.empty() || rel.is_absolute() || produced.count(rel)) continue;
    const fsys::path old = resolved_ / rel;
    const fsys::file_status st = fsys::symlink_status(old, ec);
    if (!fsys::is_regular_file(st) && !fsys::is_symlink(st)) continue;
    if (::unlink(old.c_str()) != 0 && errno != ENOENT) {
      throw WriteError(target_ / rel, errno, "remove the earlier run's");
    }
    touched.insert(old.parent_path());
  }
  if (has_last) move(last_rel);
  for (const fsys::path& dir : touched) sync_directory(dir);
  fsys::remove_all(staging_, ec);  // only empty folders are left in it
  committed_ = true;
  return files;
}

}  // namespace fleetform::io
