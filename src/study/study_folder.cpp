#include "fleetform/study/study_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <string>

#include "fleetform/io/files.hpp"

namespace fleetform::study {
namespace {

bool is_run_folder_name(const std::string& name) {
  return name.size() > 4 && name.rfind("run-", 0) == 0 &&
         name.find_first_not_of("0123456789", 4) == std::string::npos;
}

/// Removes runs/run-NNNNNN folders (and nothing else: a file the user put there stays).
void remove_kept_runs(const std::filesystem::path& dir) {
  const std::filesystem::path runs = dir / "runs";
  if (!std::filesystem::is_directory(runs)) return;
  for (const auto& entry : std::filesystem::directory_iterator(runs)) {
    if (entry.is_directory() && is_run_folder_name(entry.path().filename().string())) {
      std::filesystem::remove_all(entry.path());
    }
  }
  if (std::filesystem::is_empty(runs)) std::filesystem::remove(runs);
}

}  // namespace

FolderLock::FolderLock(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw io::WriteError(dir, ec.value(), "create folder");
  const std::filesystem::path file = dir / ".sweep.lock";
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw io::WriteError(file, errno, "create");
  while (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    if (errno == EINTR) continue;
    const int error = errno;
    ::close(fd_);
    fd_ = -1;
    if (error == EWOULDBLOCK) {
      throw StudyFolderError(dir.string() + " is in use by another `fleetform sweep` (it holds " +
                             file.string() +
                             "); wait for it to end, or choose another folder with -o DIR");
    }
    throw io::WriteError(file, error, "lock");
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

StudyFolder::StudyFolder(const std::filesystem::path& dir, const Study& study, const Plan& plan,
                         bool resume)
    : lock_(dir), journal_(dir / "results.journal", plan, resume), runs_(plan.runs.size()) {
  if (!resume) remove_kept_runs(dir);
  write_study_yaml(dir / "study.yaml", study, plan);
}

std::vector<std::optional<RunRecord>> StudyFolder::take_resumed(std::size_t& count) {
  std::vector<std::optional<RunRecord>> records(runs_);
  count = 0;
  for (RunRecord& r : journal_.take_records()) {
    const std::size_t index = r.index;
    records[index] = std::move(r);
    ++count;
  }
  return records;
}

void finish_study(const std::filesystem::path& dir, const Study& study,
                  std::vector<std::optional<RunRecord>>& records, StudyResult& result) {
  for (auto& r : records) {
    if (!r || r->status == RunStatus::stopped) {
      result.interrupted = true;  // not a result: --resume runs it again
      continue;
    }
    result.failed += r->status != RunStatus::ok;
    result.records.push_back(std::move(*r));
  }
  write_results(dir, study, result.plan, result.records);
}

}  // namespace fleetform::study
