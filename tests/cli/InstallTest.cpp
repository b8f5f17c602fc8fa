// The installed workstation (#22): `cmake --install` of this build into a temporary prefix, then
// the installed programs run from there -- idv render of an installed example scene, idv detect
// with the installed nodule model, idv-workstation --list-plugins loading the installed plugins --
// with IDV_RESOURCES unset. That they read the prefix and not the source tree is shown by taking
// a resource out of the prefix: the program then fails naming the prefix's file (the source
// tree still has it). The Debian package: cpack's .deb holds the same layout under /usr and
// declares the libraries the binaries load.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "TestSupport.h"

namespace idv {
namespace {

namespace fs = std::filesystem;

/// Runs `command` without IDV_RESOURCES (so only the program's own location can lead it to
/// its resources), with the Qt offscreen platform.
int runInstalled(const std::string& command, std::string* out) {
  return test::run("env -u IDV_RESOURCES QT_QPA_PLATFORM=offscreen " + command, out);
}

TEST(Install, InstalledProgramsFindTheirPluginsAndResourcesInThePrefix) {
  const test::TempDir dir("install");
  const fs::path prefix = dir / "prefix";
  std::string out;
  ASSERT_EQ(
      test::run("cmake --install \"" IDV_BUILD_DIR "\" --prefix \"" + prefix.string() + "\"", &out),
      0)
      << out;
  for (const char* f :
       {"bin/idv", "bin/idv-workstation", "bin/idv-fit-nodule-model",
        "lib/idv/plugins/idv-importance.so", "lib/idv/plugins/idv-slices.so",
        "share/idv/detection/nodule-model.json", "share/idv/tf/ct-lung.json",
        "share/idv/scenes/nested-spheres.json", "share/applications/idv-workstation.desktop",
        "share/icons/hicolor/scalable/apps/idv.svg"}) {
    EXPECT_TRUE(fs::exists(prefix / f)) << f;
  }
  const std::string idv = (prefix / "bin" / "idv").string();

  // The workstation loads the prefix's plugins.
  ASSERT_EQ(runInstalled((prefix / "bin" / "idv-workstation").string() + " --list-plugins", &out),
            0)
      << out;
  EXPECT_NE(out.find("Loaded: importance-driven"), std::string::npos) << out;
  EXPECT_NE(out.find((prefix / "lib/idv/plugins/idv-importance.so").string()), std::string::npos)
      << out;
  EXPECT_NE(out.find((prefix / "lib/idv/plugins/idv-slices.so").string()), std::string::npos)
      << out;

  // An installed example scene, its transfer functions from the prefix.
  const fs::path png = dir / "n.png";
  ASSERT_EQ(
      runInstalled(idv + " render \"" + (prefix / "share/idv/scenes/nested-spheres.json").string() +
                       "\" --out \"" + png.string() + "\"",
                   &out),
      0)
      << out;
  EXPECT_GT(fs::file_size(png), 1000u);

  // Detection with the installed model, on a small phantom written by the installed idv.
  ASSERT_EQ(runInstalled(idv + " phantom thorax --size 128x128x40 --effects noise --out \"" +
                             (dir / "ph").string() + "\"",
                         &out),
            0)
      << out;
  const std::string detect = idv + " detect \"" + (dir / "ph" / "CT").string() + "\" --out \"" +
                             (dir / "f.json").string() + "\"";
  ASSERT_EQ(runInstalled(detect, &out), 0) << out;
  EXPECT_NE(out.find("findings"), std::string::npos) << out;

  // Out of reach: without the prefix's model (and tf) the programs fail and name the prefix's
  // files, although the source tree's resources are where they were.
  ASSERT_TRUE(fs::exists(IDV_SOURCE_DIR "/resources/detection/nodule-model.json"));
  fs::remove(prefix / "share/idv/detection/nodule-model.json");
  EXPECT_NE(runInstalled(detect, &out), 0) << out;
  EXPECT_NE(out.find((prefix / "share/idv/detection/nodule-model.json").string()),
            std::string::npos)
      << out;
  fs::remove(prefix / "share/idv/tf/analytic-shell.json");
  EXPECT_NE(
      runInstalled(idv + " render \"" + (prefix / "share/idv/scenes/nested-spheres.json").string() +
                       "\" --out \"" + png.string() + "\"",
                   &out),
      0)
      << out;
  EXPECT_NE(out.find((prefix / "share/idv").string()), std::string::npos) << out;
}

TEST(Install, DebianPackageHoldsTheLayoutAndDeclaresItsLibraries) {
  if (!test::haveProgram("cpack") || !test::haveProgram("dpkg-shlibdeps") ||
      !test::haveProgram("dpkg-deb")) {
    GTEST_SKIP() << "cpack, dpkg-shlibdeps or dpkg-deb missing (scripts/install-deps.sh installs "
                    "dpkg-dev): the .deb is not built";
  }
  const test::TempDir dir("deb");
  std::string out;
  ASSERT_EQ(test::run("cd \"" + dir.path().string() +
                          "\" && cpack -G DEB --config \"" IDV_BUILD_DIR "/CPackConfig.cmake\"",
                      &out),
            0)
      << out;
  fs::path deb;
  for (const auto& e : fs::directory_iterator(dir.path())) {
    if (e.path().extension() == ".deb") {
      deb = e.path();
    }
  }
  ASSERT_FALSE(deb.empty()) << out;
  std::string info;
  ASSERT_EQ(test::run("dpkg-deb -I \"" + deb.string() + "\"", &info), 0) << info;
  // The libraries the programs load, as dpkg-shlibdeps found them, and the Qt platform plugins.
  for (const char* dep : {"libqt6core6", "libqt6widgets6", "libvtk9.1", "libinsighttoolkit5.2",
                          "libdcmtk17", "libtbb12", "qt6-qpa-plugins"}) {
    EXPECT_NE(info.find(dep), std::string::npos) << dep << "\n" << info;
  }
  std::string files;
  ASSERT_EQ(test::run("dpkg-deb -c \"" + deb.string() + "\"", &files), 0) << files;
  for (const char* f :
       {"./usr/bin/idv-workstation", "./usr/bin/idv", "./usr/lib/idv/plugins/idv-importance.so",
        "./usr/share/idv/detection/nodule-model.json",
        "./usr/share/applications/idv-workstation.desktop"}) {
    EXPECT_NE(files.find(f), std::string::npos) << f;
  }
  if (test::haveProgram("desktop-file-validate")) {
    EXPECT_EQ(
        test::run("desktop-file-validate \"" IDV_SOURCE_DIR "/packaging/idv-workstation.desktop\"",
                  &out),
        0)
        << out;
  }
}

}  // namespace
}  // namespace idv
