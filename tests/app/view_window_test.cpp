// `marssim view` in a real X window: Xvfb as the display, xdotool as the user.
// The viewer's own screenshot key ('p') records what the window shows after
// each key, and the screenshots must change as the keys say.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include "image_support.hpp"
#include "test_support.hpp"

namespace marssim {
namespace {

using testing::CountPixels;
using testing::CountSet;
using testing::DiffMask;
using testing::LoadPng;
using testing::ReadFile;

namespace fs = std::filesystem;

bool WaitFor(const std::function<bool()>& done, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return done();
}

int Shell(const std::string& command) { return std::system(command.c_str()); }

class ViewWindow : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(Shell("command -v Xvfb >/dev/null && command -v xdotool >/dev/null"), 0)
        << "this test needs Xvfb and xdotool (tools/debian-packages.txt: xvfb, xdotool)";
    // -displayfd: Xvfb picks a free display and writes its number when it is ready.
    ASSERT_EQ(Shell("Xvfb -displayfd 9 -screen 0 1024x768x24 -nolisten tcp 9>" + dir_ / "display" + " 2>" +
                    dir_ / "xvfb.log" + " & echo $! >" + dir_ / "xvfb.pid"),
              0);
    ASSERT_TRUE(WaitFor([&] { return ReadFile(dir_ / "display").find('\n') != std::string::npos; }, 20))
        << ReadFile(dir_ / "xvfb.log");
    display_ = ":" + ReadFile(dir_ / "display").substr(0, ReadFile(dir_ / "display").find('\n'));
  }
  void TearDown() override { Shell("kill $(cat " + dir_ / "xvfb.pid" + ") 2>/dev/null"); }

  int Xdo(const std::string& args) { return Shell("DISPLAY=" + display_ + " timeout 60 xdotool " + args + " >/dev/null"); }
  std::string Shot(int k) const {
    char name[32];
    std::snprintf(name, sizeof name, "shots/view_%03d.png", k);
    return dir_ / name;
  }
  /// Presses 'p' and waits for the screenshot to be written.
  void Screenshot(int k) {
    ASSERT_EQ(Xdo("key p"), 0);
    ASSERT_TRUE(WaitFor([&] { return fs::exists(Shot(k)) && fs::file_size(Shot(k)) > 0; }, 30)) << Shot(k);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the PNG is complete once its size settles
  }

  testing::TempDir dir_;
  std::string display_;
};

TEST_F(ViewWindow, RespondsToItsKeys) {
  const std::string scene = testing::SourceDir() + "/scenes/vw_bus.yaml";
  // In the sanitizer build, leak checks are off for the window's process only: Mesa's GLX
  // driver is loaded and unloaded at run time, so LeakSanitizer cannot name it to suppress it.
  ASSERT_EQ(Shell("(DISPLAY=" + display_ + " ASAN_OPTIONS=detect_leaks=0 '" + MARSSIM_BINARY + "' view '" + scene +
                  "' --size 640x360 --paused --screenshot-dir " + dir_ / "shots" + " >" + dir_ / "view.log" +
                  " 2>&1; echo $? >" + dir_ / "view.rc) &"),
            0);
  ASSERT_EQ(Xdo("search --sync --name 'marssim: vw_bus' windowfocus --sync"), 0) << ReadFile(dir_ / "view.log");
  Screenshot(0);        // paused at t = 0, every layer
  ASSERT_EQ(Xdo("key 1"), 0);  // terrain off
  Screenshot(1);
  ASSERT_EQ(Xdo("key 1 space"), 0);  // terrain on again, play
  std::this_thread::sleep_for(std::chrono::seconds(3));
  ASSERT_EQ(Xdo("key space"), 0);  // pause
  Screenshot(2);
  ASSERT_EQ(Xdo("key Escape"), 0);
  ASSERT_TRUE(WaitFor([&] { return fs::exists(dir_ / "view.rc") && !ReadFile(dir_ / "view.rc").empty(); }, 30));
  EXPECT_EQ(ReadFile(dir_ / "view.rc"), "0\n") << ReadFile(dir_ / "view.log");

  const osg::ref_ptr<osg::Image> start = LoadPng(Shot(0)), no_terrain = LoadPng(Shot(1)), played = LoadPng(Shot(2));
  ASSERT_TRUE(start.valid() && no_terrain.valid() && played.valid());
  ASSERT_EQ(start->s(), 640);
  ASSERT_EQ(start->t(), 360);
  const int pixels = 640 * 360;
  // '1' took the terrain away: most of the frame became sky.
  EXPECT_GT(CountPixels(*no_terrain, testing::IsBackground), CountPixels(*start, testing::IsBackground) + pixels / 4);
  // Space played the run: the scanners drew their clouds (red and blue; at t = 0
  // only the models' red and blue parts were) and the HUD's clock moved.
  const int red = CountPixels(*start, testing::IsRed), blue = CountPixels(*start, testing::IsBlue);
  EXPECT_GT(CountPixels(*played, testing::IsRed), red + 100) << red;
  EXPECT_GT(CountPixels(*played, testing::IsBlue), blue + 1000) << blue;
  EXPECT_GT(CountSet(*DiffMask(*start, *played, 8)), pixels / 50);
}

}  // namespace
}  // namespace marssim
