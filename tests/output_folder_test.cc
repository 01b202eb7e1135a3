// core/output_folder.h and core/checked_file.h: the new folder replaces the
// target only on Commit, whole; an abandoned one is removed; leftovers of a
// writer that died are cleaned (or the previous output restored) with a
// message; a second writer of the same target fails at once; a failing write
// names the path and the system's reason and leaves the target as it was.
#include "core/output_folder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace rlfj {
namespace {

namespace fs = std::filesystem;

class OutputFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("rlfj_output_folder_test_" + std::to_string(getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    target_ = (dir_ / "out").string();
  }
  void TearDown() override {
    InjectWriteFaultForTesting(-1);
    if (!HasFailure()) fs::remove_all(dir_);
  }
  static void Put(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }
  static std::string Read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  // name -> content of every file under `root` (relative names).
  static std::map<std::string, std::string> Tree(const fs::path& root) {
    std::map<std::string, std::string> t;
    for (const auto& e : fs::recursive_directory_iterator(root))
      if (e.is_regular_file()) t[fs::relative(e.path(), root).string()] = Read(e.path());
    return t;
  }
  // Entries of dir_ other than the target and the lock file.
  std::vector<std::string> Leftovers() const {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string n = e.path().filename().string();
      if (n != "out" && n != ".out.rlfj-lock") v.push_back(n);
    }
    return v;
  }
  void MakeOld() {
    fs::create_directories(target_);
    Put(fs::path(target_) / "a.txt", "old a\n");
    Put(fs::path(target_) / "b.txt", "old b\n");
  }
  const std::map<std::string, std::string> kOld = {{"a.txt", "old a\n"}, {"b.txt", "old b\n"}};

  fs::path dir_;
  std::string target_;
};

TEST_F(OutputFolderTest, CommitReplacesTheTargetWhole) {
  MakeOld();
  {
    OutputFolder f(target_);
    EXPECT_TRUE(f.TargetExists());
    EXPECT_FALSE(f.TargetEmpty());
    f.WriteFile("a.txt", "new a\n");
    f.WriteFile("c.txt", "new c\n");
    EXPECT_EQ(Tree(target_), kOld);  // nothing visible before Commit
    EXPECT_EQ(fs::path(f.path()).parent_path(), fs::path(target_).parent_path());  // same filesystem
    f.Commit();
  }
  const std::map<std::string, std::string> expected = {{"a.txt", "new a\n"}, {"c.txt", "new c\n"}};
  EXPECT_EQ(Tree(target_), expected);
  EXPECT_TRUE(Leftovers().empty());
}

TEST_F(OutputFolderTest, CommitCreatesAMissingTargetAndItsParents) {
  const std::string deep = (dir_ / "x" / "y").string();
  {
    OutputFolder f(deep);
    EXPECT_FALSE(f.TargetExists());
    f.WriteFile("r.txt", "r\n");
    f.Commit();
  }
  EXPECT_EQ(Read(fs::path(deep) / "r.txt"), "r\n");
}

TEST_F(OutputFolderTest, WithoutCommitTheTargetIsUntouchedAndTheNewFolderRemoved) {
  MakeOld();
  try {
    OutputFolder f(target_);
    f.WriteFile("a.txt", "new a\n");
    throw std::runtime_error("the command failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(Tree(target_), kOld);
  EXPECT_TRUE(Leftovers().empty());
}

TEST_F(OutputFolderTest, KeepOtherEntriesCarriesTheUsersFilesOver) {
  MakeOld();
  fs::create_directories(fs::path(target_) / "notes");
  Put(fs::path(target_) / "notes" / "n.txt", "mine\n");
  {
    OutputFolder f(target_);
    f.WriteFile("a.txt", "new a\n");
    f.KeepOtherEntries({"a.txt", "b.txt"});
    f.Commit();
  }
  const std::map<std::string, std::string> expected = {{"a.txt", "new a\n"}, {"notes/n.txt", "mine\n"}};
  EXPECT_EQ(Tree(target_), expected);
}

TEST_F(OutputFolderTest, ASecondWriterFailsAtOnceNamingTheTarget) {
  MakeOld();
  OutputFolder first(target_);
  try {
    OutputFolder second(target_);
    ADD_FAILURE() << "a second writer got the lock";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(target_), std::string::npos) << m;
    EXPECT_NE(m.find("being written by another rlfj process (pid " + std::to_string(getpid()) + ")"),
              std::string::npos)
        << m;
  }
  EXPECT_THROW(WriteOutputFile(target_, "x"), std::runtime_error);
  first.WriteFile("a.txt", "new a\n");
  first.Commit();
  EXPECT_EQ(Read(fs::path(target_) / "a.txt"), "new a\n");
}

TEST_F(OutputFolderTest, TheLockIsReleasedWithTheWriter) {
  { OutputFolder f(target_); }
  EXPECT_NO_THROW(OutputFolder g(target_));
}

TEST_F(OutputFolderTest, LeftoversOfAnInterruptedWriterAreRemovedWithAMessage) {
  MakeOld();
  fs::create_directories(dir_ / ".out.rlfj-new");
  Put(dir_ / ".out.rlfj-new" / "a.txt", "half");
  fs::create_directories(dir_ / ".out.rlfj-old");
  Put(dir_ / ".out.rlfj-old" / "a.txt", "older");
  ::testing::internal::CaptureStderr();
  { OutputFolder f(target_); }
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("removed " + (dir_ / ".out.rlfj-new").string()), std::string::npos) << err;
  EXPECT_NE(err.find("removed " + (dir_ / ".out.rlfj-old").string()), std::string::npos) << err;
  EXPECT_EQ(Tree(target_), kOld);
  EXPECT_TRUE(Leftovers().empty());
}

TEST_F(OutputFolderTest, APreviousOutputLeftBetweenTheTwoRenamesIsRestored) {
  // The fallback swap died after target -> .rlfj-old and before new -> target.
  MakeOld();
  fs::rename(target_, dir_ / ".out.rlfj-old");
  fs::create_directories(dir_ / ".out.rlfj-new");
  Put(dir_ / ".out.rlfj-new" / "a.txt", "new a\n");
  ::testing::internal::CaptureStderr();
  { OutputFolder f(target_); }
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("restored " + target_), std::string::npos) << err;
  EXPECT_EQ(Tree(target_), kOld);
  EXPECT_TRUE(Leftovers().empty());
}

TEST_F(OutputFolderTest, AFailingWriteNamesThePathAndReasonAndKeepsTheTarget) {
  MakeOld();
  for (long long budget : {0LL, 3LL, 99LL}) {  // the two files need 100 bytes
    try {
      OutputFolder f(target_);
      InjectWriteFaultForTesting(budget);
      f.WriteFile("a.txt", std::string(50, 'x'));
      f.WriteFile("b.txt", std::string(50, 'y'));
      f.Commit();
      ADD_FAILURE() << "no error with a budget of " << budget << " bytes";
    } catch (const WriteError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("No space left on device"), std::string::npos) << m;
      EXPECT_NE(m.find(".out.rlfj-new/"), std::string::npos) << m;
      EXPECT_EQ(e.error_number(), ENOSPC);
    }
    InjectWriteFaultForTesting(-1);
    EXPECT_EQ(Tree(target_), kOld) << budget;
    EXPECT_TRUE(Leftovers().empty()) << budget;
  }
}

TEST_F(OutputFolderTest, WriteOutputFileReplacesAFileOrLeavesItOnFailure) {
  const std::string file = (dir_ / "out").string();
  WriteOutputFile(file, "first\n");
  EXPECT_EQ(Read(file), "first\n");
  WriteOutputFile(file, "second\n");
  EXPECT_EQ(Read(file), "second\n");
  InjectWriteFaultForTesting(2);
  EXPECT_THROW(WriteOutputFile(file, "third\n"), WriteError);
  InjectWriteFaultForTesting(-1);
  EXPECT_EQ(Read(file), "second\n");
  EXPECT_TRUE(Leftovers().empty());
}

TEST_F(OutputFolderTest, RejectsATargetThatIsAFileAndNamesThatAreNoTarget) {
  Put(target_, "a file");
  EXPECT_THROW(OutputFolder f(target_), std::runtime_error);
  EXPECT_EQ(Read(target_), "a file");
  EXPECT_THROW(OutputFolder f("."), std::runtime_error);
  EXPECT_THROW(OutputFolder f(".."), std::runtime_error);
}

TEST_F(OutputFolderTest, CheckedFileReportsEveryFailure) {
  // A folder that does not exist: the create fails, naming the path.
  try {
    CheckedFile f((dir_ / "missing" / "x").string());
    ADD_FAILURE();
  } catch (const WriteError& e) {
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find((dir_ / "missing" / "x").string()), std::string::npos) << e.what();
  }
  // /dev/full: the device is always full; the write (not a later close) fails.
  if (fs::exists("/dev/full")) {
    CheckedFile f("/dev/full");
    try {
      f.Write("x");
      ADD_FAILURE() << "a write to /dev/full succeeded";
    } catch (const WriteError& e) {
      EXPECT_NE(std::string(e.what()).find("cannot write /dev/full: No space left on device"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace rlfj
