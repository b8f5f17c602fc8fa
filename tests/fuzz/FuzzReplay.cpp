// Replays every input kept under tests/fuzz-regressions/<target>/ (crashes the fuzzers found,
// and the seeds that reach the interesting paths) through the fuzz target's own harness, in an
// ordinary build: a harness that aborts or throws fails the test.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

TEST(FuzzReplay, EveryKeptInputRunsCleanly) {
  const std::filesystem::path dir =
      std::filesystem::path(IDV_SOURCE_DIR) / "tests" / "fuzz-regressions" / IDV_FUZZ_TARGET;
  ASSERT_TRUE(std::filesystem::is_directory(dir)) << dir;
  int inputs = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (!e.is_regular_file() || e.path().filename() == "README.md") {
      continue;
    }
    std::ifstream in(e.path(), std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
    SCOPED_TRACE(e.path().filename().string());
    EXPECT_EQ(
        LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()),
        0);
    ++inputs;
  }
  EXPECT_GT(inputs, 0) << "no kept inputs in " << dir;
}

}  // namespace
