#include <fstream>

#include <gtest/gtest.h>

#include "TestSupport.h"
#include "idv/core/Errors.h"
#include "idv/core/StagedPath.h"

namespace idv {
namespace {

namespace fs = std::filesystem;

TEST(StagedPath, NothingAppearsUntilCommit) {
  test::TempDir dir("staged");
  const fs::path target = dir / "out.txt";
  {
    StagedPath staged(target);
    std::ofstream(staged.temp()) << "partial";
    EXPECT_FALSE(fs::exists(target));
  }  // no commit: as if the job failed
  EXPECT_FALSE(fs::exists(target));
  EXPECT_TRUE(fs::is_empty(dir.path()));  // the temporary file is gone too
}

TEST(StagedPath, CommitReplacesFileAndEmptyFolderButNeverAFullFolder) {
  test::TempDir dir("staged");
  const fs::path file = dir / "a.txt";
  std::ofstream(file) << "old";
  {
    StagedPath staged(file);
    std::ofstream(staged.temp()) << "new";
    staged.commit();
  }
  std::ifstream in(file);
  std::string text;
  in >> text;
  EXPECT_EQ(text, "new");

  const fs::path full = dir / "full";
  fs::create_directories(full);
  std::ofstream(full / "keep.txt") << "precious";
  StagedPath staged(full);
  fs::create_directories(staged.temp());
  EXPECT_THROW(staged.commit(), InputError);
  EXPECT_TRUE(fs::exists(full / "keep.txt"));
}

}  // namespace
}  // namespace idv
