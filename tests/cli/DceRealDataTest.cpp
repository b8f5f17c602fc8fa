// `idv dce` on a real dynamic MR acquisition (../shared/data/imagedata-dynamic: a Siemens
// fl3d_dynamic of a phantom, 3 phases x 3 slices, no contrast given): the three phases with
// their acquisition times, motion correction skipped with a warning (three slices), no lesion
// without a mask, and a kinetic map with no voxel classified (nothing enhanced).
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "TestSupport.h"
#include "idv/core/ItkImageIo.h"

namespace idv {
namespace {

namespace fs = std::filesystem;

TEST(DceRealData, ThreePhaseDynamicMrWithoutContrastHasNoEnhancement) {
  const fs::path data = fs::path(IDV_SHARED_DATA_DIR) / "imagedata-dynamic";
  if (!fs::exists(data)) {
    GTEST_SKIP() << data << " is absent (see ../shared/data/MANIFEST.md)";
  }
  test::TempDir dir("dce-real");
  std::string out;
  ASSERT_EQ(
      test::run(std::string(IDV_CLI) + " dce " + data.string() + " --out " + (dir / "dce").string(),
                &out),
      0)
      << out;
  EXPECT_NE(out.find("motion correction skipped"), std::string::npos) << out;
  const auto j = nlohmann::json::parse(std::ifstream(dir / "dce" / "lesions.json"));
  EXPECT_EQ(j["phases"], 3);
  const auto t = j["times_s"].get<std::vector<double>>();
  ASSERT_EQ(t.size(), 3U);
  EXPECT_NEAR(t[1], 2.99, 0.01);  // AcquisitionTime 14:35:31.66, :34.65, :37.64
  EXPECT_NEAR(t[2], 5.98, 0.01);
  EXPECT_TRUE(j["lesions"].empty());
  EXPECT_FALSE(j["motion_correction"]["applied"].get<bool>());
  const LabelVolume map = readLabelFile(dir / "dce" / "kinetic-map.nrrd");
  EXPECT_EQ(map.geometry().size().z, 3);
  EXPECT_EQ(map.countVoxels(1) + map.countVoxels(2) + map.countVoxels(3), 0);
}

}  // namespace
}  // namespace idv
