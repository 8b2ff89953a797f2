#include "report.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "marssim/core/error.hpp"
#include "process_pool.hpp"
#include "test_support.hpp"

namespace marssim::app {
namespace {

using marssim::testing::ReadFile;
using marssim::testing::RunMarssim;
using marssim::testing::TempDir;
using marssim::testing::WriteFile;
namespace fs = std::filesystem;

/// A run and a sweep of two seeds, made once for every test here.
class ReportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    WriteFile(*dir_ / "s.yaml", marssim::testing::ShortScene(1.0));
    ASSERT_EQ(RunMarssim({"run", *dir_ / "s.yaml", "--out", *dir_ / "run"}).exit_code, 0);
    ASSERT_EQ(RunMarssim({"sweep", *dir_ / "s.yaml", "--out", *dir_ / "sweep", "--seeds", "1-2", "--set", "duration_s=0.5"}).exit_code, 0);
  }
  static void TearDownTestSuite() { delete dir_; }
  static TempDir* dir_;
};
TempDir* ReportTest::dir_ = nullptr;

/// Whether the plot `id` is in `html` and draws at least one data element.
bool PlotHasData(const std::string& html, const std::string& id) {
  const std::size_t start = html.find("id=\"" + id + "\"");
  if (start == std::string::npos) return false;
  const std::size_t end = html.find("</svg>", start);
  return html.substr(start, end - start).find("class=\"data\"") != std::string::npos;
}

const std::vector<std::string> kRunPlots = {"plot-top", "plot-height", "plot-coverage", "plot-points", "plot-phases", "plot-imu"};

TEST_F(ReportTest, ARunReportDrawsEveryPlotWithData) {
  WriteReport(*dir_ / "run", *dir_ / "run.html");
  const std::string html = ReadFile(*dir_ / "run.html");
  for (const std::string& id : kRunPlots) EXPECT_TRUE(PlotHasData(html, id)) << id;
  EXPECT_EQ(html.find("<script"), std::string::npos);  // self-contained: nothing to run or fetch
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg"));
  EXPECT_EQ(html.find("https://"), std::string::npos);
}

TEST_F(ReportTest, ASweepReportHasOneRowPerRunAndItsDistributions) {
  // The report reads the folders and leaves the sweep's files alone.
  const std::string aggregate_before = ReadFile(*dir_ / "sweep/aggregate.json");
  fs::remove(*dir_ / "sweep/aggregate.csv");
  WriteReport(*dir_ / "sweep", *dir_ / "sweep.html");
  EXPECT_FALSE(fs::exists(*dir_ / "sweep/aggregate.csv"));
  EXPECT_EQ(ReadFile(*dir_ / "sweep/aggregate.json"), aggregate_before);
  const std::string html = ReadFile(*dir_ / "sweep.html");
  std::size_t rows = 0;
  for (std::size_t at = html.find("<tr class=\"run\">"); at != std::string::npos; at = html.find("<tr class=\"run\">", at + 1)) ++rows;
  EXPECT_EQ(rows, 2u);
  EXPECT_TRUE(PlotHasData(html, "plot-dist-0"));
  EXPECT_NE(html.find("vehicles[0].points"), std::string::npos);
}

TEST_F(ReportTest, RefusesAFolderThatIsNeitherARunNorASweep) {
  TempDir other;
  const auto r = RunMarssim({"report", other.path(), "--out", other / "x.html"});
  marssim::testing::ExpectOneLineError(r, "neither a run (summary.json) nor a sweep (sweep.json) folder");
  EXPECT_FALSE(fs::exists(other / "x.html"));
}

/// Debian's chromium, headless: the page loads without console errors, every
/// plot is in the DOM it built, with data, and a screenshot is kept in the
/// test's output folder (MARSSIM_TEST_OUTPUT_DIR).
TEST_F(ReportTest, OpensInHeadlessChromium) {
  ASSERT_TRUE(OnPath("chromium")) << "chromium is a test dependency (tools/debian-test-packages.txt)";
  const fs::path shots = fs::path(MARSSIM_TEST_OUTPUT_DIR) / "report";
  fs::create_directories(shots);
  for (const std::string which : {"run", "sweep"}) {
    const std::string html = *dir_ / (which + ".html");
    WriteReport(*dir_ / which, html);
    const std::vector<std::string> chromium = {"chromium", "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                                               "--enable-logging=stderr", "--v=0", "--window-size=1100,3400"};
    std::vector<std::string> dump = chromium;
    dump.insert(dump.end(), {"--dump-dom", "file://" + html});
    const std::string dump_log = (shots / (which + ".dom.log")).string();
    const CapturedOutput dom = RunCaptured(dump, dump_log);  // chromium's own chatter (D-Bus, GPU) to its log
    ASSERT_EQ(dom.exit_code, 0) << ReadFile(dump_log);
    EXPECT_FALSE(std::regex_search(ReadFile(dump_log), std::regex("CONSOLE|Uncaught"))) << ReadFile(dump_log);
    for (const std::string& id : which == "run" ? kRunPlots : std::vector<std::string>{"plot-dist-0"}) {
      EXPECT_TRUE(PlotHasData(dom.out, id)) << which << ": " << id;
    }
    const fs::path png = shots / (which + ".png");
    fs::remove(png);
    std::vector<std::string> shot = chromium;
    shot.insert(shot.end(), {"--screenshot=" + png.string(), "file://" + html});
    const std::string shot_log = (shots / (which + ".screenshot.log")).string();
    ASSERT_EQ(RunCaptured(shot, shot_log).exit_code, 0) << ReadFile(shot_log);
    EXPECT_GT(fs::file_size(png), 10000u);
    EXPECT_FALSE(std::regex_search(ReadFile(shot_log), std::regex("CONSOLE|Uncaught"))) << ReadFile(shot_log);
  }
}

}  // namespace
}  // namespace marssim::app
