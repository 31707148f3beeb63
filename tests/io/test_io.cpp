// Files that are complete or absent: checked writes (CsvWriter, write_file), staged folders and
// safe folder names.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fleetform/io/csv_writer.hpp"
#include "fleetform/io/files.hpp"
#include "fleetform/io/staged_folder.hpp"
#include "test_files.hpp"

namespace io = fleetform::io;
namespace fsys = std::filesystem;

using fleetform::testing::read_file;

namespace {

std::filesystem::path fresh_dir(const std::string& name) {
  return fleetform::testing::fresh_dir(std::filesystem::path("io") / name);
}

void write(const fsys::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

bool running_as_root() {
  return ::geteuid() == 0;
}

/// Makes a folder read-only for the test's duration (and writable again afterwards, so it can be
/// removed).
struct ReadOnly {
  fsys::path dir;
  explicit ReadOnly(fsys::path d) : dir(std::move(d)) { ::chmod(dir.c_str(), 0555); }
  ~ReadOnly() { ::chmod(dir.c_str(), 0755); }
};

}  // namespace

// --- CsvWriter and write_file ---------------------------------------------------------------

TEST(CsvWriter, WritesHeaderRowsAndNumbers) {
  const fsys::path file = fresh_dir("csv") / "a.csv";
  {
    io::CsvWriter csv(file, "t,x,name");
    csv.field(0.5).field(3).field("a").end_row();
    csv.field(std::numeric_limits<double>::quiet_NaN()).field(-7).field("b").end_row();
    csv.close();
    csv.close();  // a second close does nothing
  }
  EXPECT_EQ(read_file(file), "t,x,name\n0.5,3,a\nnan,-7,b\n");
}

TEST(CsvWriter, TextsWithACommaOrAQuoteAreQuoted) {
  const fsys::path file = fresh_dir("csv-quoted") / "a.csv";
  {
    io::CsvWriter csv(file, "name,n");
    csv.text_field("../x,y").field(1).end_row();
    csv.text_field("say \"hi\"").field(2).end_row();
    csv.text_field("plain name").field(3).end_row();
    csv.close();
  }
  EXPECT_EQ(read_file(file), "name,n\n\"../x,y\",1\n\"say \"\"hi\"\"\",2\nplain name,3\n");
}

TEST(CsvWriter, DestructorWritesTheBufferedRows) {
  const fsys::path file = fresh_dir("csv-dtor") / "a.csv";
  {
    io::CsvWriter csv(file, "a");
    csv.field(1).end_row();
  }
  EXPECT_EQ(read_file(file), "a\n1\n");
}

TEST(CsvWriter, AFullDiskThrowsNamingTheFileAndTheReason) {
  if (!fsys::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  io::CsvWriter csv("/dev/full", "a,b");
  csv.field(1).field(2).end_row();
  try {
    csv.flush();
    FAIL() << "flush on /dev/full did not throw";
  } catch (const io::WriteError& e) {
    EXPECT_EQ(e.error_number(), ENOSPC);
    EXPECT_EQ(e.path(), fsys::path("/dev/full"));
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::strerror(ENOSPC)), std::string::npos) << e.what();
  }
  // Later writes and close() keep failing with the same reason; the destructor does not throw.
  EXPECT_THROW(csv.flush(), io::WriteError);
  EXPECT_THROW(csv.close(), std::runtime_error);
}

TEST(CsvWriter, AFullDiskThrowsFromEndRowOnceTheBufferIsLarge) {
  if (!fsys::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  io::CsvWriter csv("/dev/full", "a");
  const std::string wide(1000, 'x');
  EXPECT_THROW(
      {
        for (int i = 0; i < 10000; ++i) csv.field(wide).end_row();
      },
      io::WriteError);
}

TEST(CsvWriter, AppendedRowsAreTheSameBytesAsRowsWrittenFieldByField) {
  const fsys::path dir = fresh_dir("csv-append");
  auto row = [](auto& out, int i) {
    out.field(0.1 * i).field(i).field("r").field(1e-300 * i).field(-1.0 / 3.0);
    out.end_row();
  };
  {
    io::CsvWriter direct(dir / "direct.csv", "a,b,c,d,e");
    io::CsvWriter appended(dir / "appended.csv", "a,b,c,d,e");
    io::CsvRows chunk;
    for (int i = 0; i < 2000; ++i) {
      row(direct, i);
      row(chunk, i);
      if (i % 300 == 299) {  // chunks of different sizes, the last one short
        appended.append(chunk);
        chunk.clear();
      }
    }
    appended.append(chunk);
    direct.close();
    appended.close();
  }
  const std::string text = read_file(dir / "direct.csv");
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2001);
  EXPECT_EQ(read_file(dir / "appended.csv"), text);
}

TEST(CsvWriter, AppendingRowsBeyondTheBufferGoesStraightToTheFile) {
  const fsys::path file = fresh_dir("csv-append-large") / "a.csv";
  io::CsvRows big;
  const std::string wide(1000, 'y');
  for (int i = 0; i < 3000; ++i) big.field(i).field(wide).end_row();  // 3 MB > the 1 MiB buffer
  {
    io::CsvWriter csv(file, "i,w");
    csv.field(-1).field("first").end_row();
    csv.append(big);
    csv.field(-2).field("last").end_row();
    csv.close();
  }
  EXPECT_EQ(read_file(file), "i,w\n-1,first\n" + std::string(big.text()) + "-2,last\n");
}

TEST(CsvWriter, AppendInsideAnUnfinishedRowIsALogicError) {
  const fsys::path file = fresh_dir("csv-append-open") / "a.csv";
  io::CsvWriter csv(file, "a,b");
  io::CsvRows rows;
  rows.field(1).field(2).end_row();
  csv.field(0);
  EXPECT_THROW(csv.append(rows), std::logic_error);
  rows.field(3);
  io::CsvRows more;
  EXPECT_THROW(rows.append(more), std::logic_error);
}

TEST(CsvWriter, AppendToAFullDiskThrows) {
  if (!fsys::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  io::CsvWriter csv("/dev/full", "a");
  io::CsvRows big;
  const std::string wide(1000, 'z');
  for (int i = 0; i < 2000; ++i) big.field(wide).end_row();
  EXPECT_THROW(csv.append(big), io::WriteError);
}

TEST(CsvWriter, CloseReportsAFullDisk) {
  if (!fsys::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  io::CsvWriter csv("/dev/full", "a");
  EXPECT_THROW(csv.close(), io::WriteError);
}

TEST(CsvWriter, AFolderWithoutWritePermissionThrowsNamingTheFile) {
  if (running_as_root()) GTEST_SKIP() << "root ignores file permissions";
  const fsys::path dir = fresh_dir("csv-ro");
  ReadOnly ro(dir);
  try {
    io::CsvWriter csv(dir / "a.csv", "a");
    FAIL() << "no throw";
  } catch (const io::WriteError& e) {
    EXPECT_EQ(e.error_number(), EACCES);
    EXPECT_NE(std::string(e.what()).find((dir / "a.csv").string()), std::string::npos);
  }
}

TEST(WriteFile, WritesTextAndReportsAFullDisk) {
  const fsys::path file = fresh_dir("write-file") / "m.json";
  io::write_file(file, "{}\n");
  EXPECT_EQ(read_file(file), "{}\n");
  io::write_file(file, "x");  // truncates
  EXPECT_EQ(read_file(file), "x");
  if (fsys::exists("/dev/full")) {
    EXPECT_THROW(io::write_file("/dev/full", "text"), io::WriteError);
  }
}

// --- safe_path_component ----------------------------------------------------------------------

TEST(SafePathComponent, KeepsSafeNamesAndNeutralisesPaths) {
  EXPECT_EQ(io::safe_path_component("paper-fig6"), "paper-fig6");
  EXPECT_EQ(io::safe_path_component("My_run.v2"), "My_run.v2");
  EXPECT_EQ(io::safe_path_component("/etc"), "etc");
  EXPECT_EQ(io::safe_path_component("a/../../b"), "a-..-..-b");
  EXPECT_EQ(io::safe_path_component("two  words\t\n!"), "two-words");
  EXPECT_EQ(io::safe_path_component(".hidden"), "hidden");
  EXPECT_EQ(io::safe_path_component("caf\xc3\xa9 run"), "caf-run");
  EXPECT_EQ(io::safe_path_component(std::string(300, 'a')), std::string(100, 'a'));
  EXPECT_EQ(io::safe_path_component(std::string(99, 'a') + "/b"), std::string(99, 'a'));
}

TEST(SafePathComponent, IsEmptyWhenNothingUsableIsLeft) {
  for (const char* name : {"", ".", "..", "...", "/", "//..//", "\x01\x02", "-", "./-"}) {
    EXPECT_EQ(io::safe_path_component(name), "") << name;
  }
}

TEST(SafePathComponent, NeverYieldsADotFolderOrASeparator) {
  const std::vector<std::string> names = {"../x", "./.", "a/b", "\\..\\", "..\x7f..", " . "};
  for (const std::string& name : names) {
    const std::string c = io::safe_path_component(name);
    EXPECT_NE(c, ".");
    EXPECT_NE(c, "..");
    EXPECT_EQ(c.find('/'), std::string::npos) << name;
    if (!c.empty()) {
      EXPECT_NE(c.front(), '.') << name;
    }
  }
}

// --- StagedFolder -----------------------------------------------------------------------------

TEST(StagedFolder, StagesNextToTheTargetAndRenamesANewFolderIntoPlace) {
  const fsys::path root = fresh_dir("staged-new");
  const fsys::path target = root / "run";
  fsys::path staging;
  {
    io::StagedFolder staged(target);
    staging = staged.staging();
    EXPECT_EQ(staging.parent_path(), fsys::canonical(root));
    EXPECT_EQ(staging.filename().string(), "run.tmp-" + std::to_string(::getpid()));
    EXPECT_TRUE(fsys::is_directory(staging));
    EXPECT_FALSE(fsys::exists(target));  // nothing appears before the commit
    write(staging / "a.csv", "new a");
    fsys::create_directories(staging / "plots");
    write(staging / "plots" / "map.png", "png");
    const std::vector<fsys::path> moved = staged.commit({});
    EXPECT_EQ(moved, (std::vector<fsys::path>{"a.csv", "plots/map.png"}));
    EXPECT_TRUE(staged.committed());
  }
  EXPECT_EQ(read_file(target / "a.csv"), "new a");
  EXPECT_EQ(read_file(target / "plots" / "map.png"), "png");
  EXPECT_FALSE(fsys::exists(staging));
}

TEST(StagedFolder, ReplacesOwnedFilesAndKeepsEverythingElse) {
  const fsys::path target = fresh_dir("staged-existing") / "run";
  fsys::create_directories(target / "plots");
  write(target / "a.csv", "old a");
  write(target / "stale.csv", "old stale");               // owned, not produced: removed
  write(target / "notes.txt", "mine");                    // not owned: kept
  write(target / "plots" / "map.png", "old map");         // replaced
  write(target / "plots" / "slam_nees.png", "old nees");  // owned figure, not produced: removed
  write(target / "plots" / "photo.png", "mine");          // a user's picture: kept
  fsys::create_directories(target / "sub.csv");           // an owned name that is a folder: kept
  const std::vector<fsys::path> owned = {"a.csv",         "stale.csv",           "last.json",
                                         "plots/map.png", "plots/slam_nees.png", "sub.csv"};
  {
    io::StagedFolder staged(target);
    write(staged.staging() / "a.csv", "new a");
    write(staged.staging() / "last.json", "new last");
    fsys::create_directories(staged.staging() / "plots");
    write(staged.staging() / "plots" / "map.png", "new map");
    staged.commit(owned, "last.json");
  }
  EXPECT_EQ(read_file(target / "a.csv"), "new a");
  EXPECT_EQ(read_file(target / "last.json"), "new last");
  EXPECT_EQ(read_file(target / "plots" / "map.png"), "new map");
  EXPECT_FALSE(fsys::exists(target / "stale.csv"));
  EXPECT_FALSE(fsys::exists(target / "plots" / "slam_nees.png"));
  EXPECT_EQ(read_file(target / "notes.txt"), "mine");
  EXPECT_EQ(read_file(target / "plots" / "photo.png"), "mine");
  EXPECT_TRUE(fsys::is_directory(target / "sub.csv"));
}

TEST(StagedFolder, WithoutCommitTheTargetIsUntouchedAndTheStagingFolderRemoved) {
  const fsys::path target = fresh_dir("staged-abandon") / "run";
  fsys::create_directories(target);
  write(target / "a.csv", "old a");
  fsys::path staging;
  {
    io::StagedFolder staged(target);
    staging = staged.staging();
    write(staging / "a.csv", "half");
    write(staging / "b.csv", "new b");
  }  // e.g. an exception: no commit
  EXPECT_EQ(read_file(target / "a.csv"), "old a");
  EXPECT_FALSE(fsys::exists(target / "b.csv"));
  EXPECT_FALSE(fsys::exists(staging));
}

TEST(StagedFolder, ALeftoverStagingFolderIsReplacedByAFreshOne) {
  const fsys::path root = fresh_dir("staged-leftover");
  const fsys::path leftover = root / ("run.tmp-" + std::to_string(::getpid()));
  fsys::create_directories(leftover);
  write(leftover / "old.csv", "from a killed run");
  io::StagedFolder staged(root / "run");
  EXPECT_TRUE(fsys::is_empty(staged.staging()));
}

TEST(StagedFolder, AcceptsATrailingSlashAndRejectsRootsAndFiles) {
  const fsys::path root = fresh_dir("staged-paths");
  {
    io::StagedFolder staged(root.string() + "/run/");
    EXPECT_EQ(staged.staging().filename().string(), "run.tmp-" + std::to_string(::getpid()));
  }
  EXPECT_THROW(io::StagedFolder("/"), io::WriteError);
  write(root / "file", "x");
  try {
    io::StagedFolder staged(root / "file");
    FAIL() << "a file accepted as the target";
  } catch (const io::WriteError& e) {
    EXPECT_EQ(e.error_number(), ENOTDIR);
  }
}

TEST(StagedFolder, AReadOnlyParentFailsBeforeAnythingIsWritten) {
  if (running_as_root()) GTEST_SKIP() << "root ignores file permissions";
  const fsys::path root = fresh_dir("staged-ro");
  ReadOnly ro(root);
  try {
    io::StagedFolder staged(root / "run");
    FAIL() << "no throw";
  } catch (const io::WriteError& e) {
    EXPECT_EQ(e.error_number(), EACCES);
    EXPECT_NE(std::string(e.what()).find("run.tmp-"), std::string::npos) << e.what();
  }
}

TEST(StagedFolder, AnExistingTargetWithoutWritePermissionFailsAtOnce) {
  if (running_as_root()) GTEST_SKIP() << "root ignores file permissions";
  const fsys::path target = fresh_dir("staged-ro-target") / "run";
  fsys::create_directories(target);
  ReadOnly ro(target);
  EXPECT_THROW(io::StagedFolder staged(target), io::WriteError);
}

TEST(StagedFolder, CommitTwiceIsALogicError) {
  const fsys::path target = fresh_dir("staged-twice") / "run";
  io::StagedFolder staged(target);
  staged.commit({});
  EXPECT_THROW(staged.commit({}), std::logic_error);
}
