// Collecting a sweep: a hand-made sweep folder with known metrics -> results table, summary
// statistics worked out by hand, plots drawn where the numbers say, base64 and the report.
#include "ceilsim/sweep/sweep_results.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "ceilsim/core/atomic_file.h"
#include "ceilsim/sweep/atomic_file.h"
#include "ceilsim/sweep/sweep_plot.h"
#include "ceilsim/sweep/sweep_report.h"

namespace ceilsim::sweep {
namespace {

namespace fs = std::filesystem;

// Share 0.1 x seeds 1, 2, 3 and share 0.3 x seeds 1, 2, 3; run 0005 failed.
struct Fixture {
  std::string dir;
  SweepPlan plan;
  Fixture() {
    dir = (fs::temp_directory_path() / ("ceilsim_sweep_results." + std::to_string(getpid())))
              .string();
    fs::remove_all(dir);
    plan.verb = "run";
    plan.keys = {"localization.scan_information_share"};
    const char* shares[] = {"0.1", "0.1", "0.1", "0.3", "0.3", "0.3"};
    // ate: 1, 2, 4 (mean 7/3) and 0.5, 0.25, - (failed)
    const char* metrics[] = {
        R"({"seed": 1, "ate.estimate_m": 1, "mode": "icp", "rpe": null})",
        R"({"seed": 2, "ate.estimate_m": 2, "mode": "icp", "rpe": 0.5})",
        R"({"seed": 3, "ate.estimate_m": 4, "mode": "icp", "rpe": 1.5})",
        R"({"seed": 1, "ate.estimate_m": 0.5, "mode": "icp", "rpe": 0.1})",
        R"({"seed": 2, "ate.estimate_m": 0.25, "mode": "a,\"b\"", "extra": 7})",
        nullptr};
    for (int i = 0; i < 6; ++i) {
      SweepRun r;
      r.index = i;
      r.id = "000" + std::to_string(i);
      r.world = "default";
      r.seed = uint64_t(i % 3 + 1);
      r.values = {{"localization.scan_information_share", shares[i]}};
      fs::create_directories(RunDir(dir, r));
      if (metrics[i])
        WriteFileAtomically(RunDir(dir, r) + "/metrics.json", metrics[i]);
      else
        WriteFileAtomically(RunDir(dir, r) + "/failed.json",
                            R"({"exit_code": 2, "message": "ceilsim: bad world"})");
      plan.runs.push_back(r);
    }
  }
};

TEST(SweepResultsTest, ResultsTableHoldsEveryRunAndMetric) {
  Fixture f;
  const std::vector<RunResult> rs = ReadResults(f.dir, f.plan);
  ASSERT_EQ(rs.size(), 6u);
  EXPECT_EQ(rs[5].state, RunState::kFailed);
  EXPECT_EQ(rs[5].exit_code, 2);
  const Table t = ResultsTable(f.plan, rs);
  EXPECT_EQ(t.header, (std::vector<std::string>{
                          "run", "world", "seed", "localization.scan_information_share", "status",
                          "exit_code", "ate.estimate_m", "mode", "rpe", "extra"}));
  EXPECT_EQ(t.rows[0], (std::vector<std::string>{"0000", "default", "1", "0.1", "done", "", "1",
                                                 "icp", "", ""}));
  EXPECT_EQ(t.rows[4][6], "0.25");
  EXPECT_EQ(t.rows[4][9], "7");
  EXPECT_EQ(t.rows[5], (std::vector<std::string>{"0005", "default", "3", "0.3", "failed", "2", "",
                                                 "", "", ""}));
  const std::string csv = ToCsv(t);
  EXPECT_NE(csv.find("\n0004,default,2,0.3,done,,0.25,\"a,\"\"b\"\"\",,7\n"), std::string::npos)
      << csv;
}

TEST(SweepResultsTest, SummaryOverSeedsWorkedOutByHand) {
  Fixture f;
  const std::vector<SummaryRow> rows = Summarize(f.plan, ReadResults(f.dir, f.plan));
  // numeric metrics: ate.estimate_m, rpe, extra (mode is a string); 2 settings.
  ASSERT_EQ(rows.size(), 6u);
  const SummaryRow& a = rows[0];
  EXPECT_EQ(a.metric, "ate.estimate_m");
  EXPECT_EQ(a.values, std::vector<std::string>{"0.1"});
  EXPECT_EQ(a.n, 3);
  EXPECT_NEAR(a.mean, 7.0 / 3.0, 1e-15);
  // ((1 - 7/3)^2 + (2 - 7/3)^2 + (4 - 7/3)^2) / 2 = (16 + 1 + 25) / 18 = 7/3
  EXPECT_NEAR(a.std, std::sqrt(7.0 / 3.0), 1e-15);
  EXPECT_EQ(a.min, 1.0);
  EXPECT_EQ(a.max, 4.0);
  const SummaryRow& rpe = rows[1];  // null in seed 1: two numbers
  EXPECT_EQ(rpe.metric, "rpe");
  EXPECT_EQ(rpe.n, 2);
  EXPECT_NEAR(rpe.mean, 1.0, 1e-15);
  EXPECT_NEAR(rpe.std, std::sqrt(0.5), 1e-15);  // (0.25 + 0.25) / 1
  const SummaryRow& b = rows[3];                // share 0.3: the failed run left out
  EXPECT_EQ(b.values, std::vector<std::string>{"0.3"});
  EXPECT_EQ(b.n, 2);
  EXPECT_NEAR(b.mean, 0.375, 1e-15);
  EXPECT_NEAR(b.std, std::sqrt(2 * 0.125 * 0.125), 1e-15);
  const SummaryRow& extra = rows[5];
  EXPECT_EQ(extra.n, 1);
  EXPECT_TRUE(std::isnan(extra.std));
  const Table t = SummaryTable(f.plan, rows);
  EXPECT_EQ(t.rows[5],
            (std::vector<std::string>{"default", "0.3", "extra", "1", "7", "", "7", "7"}));
}

TEST(SweepResultsTest, FormatNumberRoundTrips) {
  for (double v : {0.1, 1.0 / 3.0, 7.0 / 3.0, 1e-300, 123456789.125, -0.0096})
    EXPECT_EQ(std::stod(FormatNumber(v)), v);
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(NAN), "");
}

TEST(SweepPlotTest, DotsAndMeanLineLandWhereTheFrameSays) {
  PlotData d;
  d.title = "t";
  PlotSeries s;
  s.dots = {{0, 0}, {0, 2}, {10, 4}, {10, 6}};
  s.mean = {{0, 1}, {10, 5}};
  d.series = {s};
  const int w = 400, h = 300;
  const PlotFrame f = FrameOf(d, w, h);
  // x in [0, 10] padded by 5 % = [-0.5, 10.5]; y in [0, 6] -> [-0.3, 6.3].
  EXPECT_DOUBLE_EQ(f.x0, -0.5);
  EXPECT_DOUBLE_EQ(f.x1, 10.5);
  EXPECT_DOUBLE_EQ(f.y0, -0.3);
  EXPECT_DOUBLE_EQ(f.y1, 6.3);
  EXPECT_EQ(f.left, 70);
  EXPECT_EQ(f.right, w - 20);
  // X(0) = 70 + round(0.5 / 11 * 310) = 70 + 14
  EXPECT_EQ(f.X(0), 84);
  const Image<Rgb> img = DrawPlot(d, w, h);
  const Rgb blue = SeriesColor(0);
  for (const auto& [x, y] : s.dots) EXPECT_EQ(img.at(f.X(x), f.Y(y)), blue) << x << "," << y;
  // the mean line halfway: (5, 3)
  EXPECT_EQ(img.at(f.X(5), f.Y(3)), blue);
  // nowhere near the data: white
  EXPECT_EQ(img.at(f.X(5), f.Y(5.5)), (Rgb{255, 255, 255}));
  const std::string png = EncodePng(img);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

TEST(SweepPlotTest, PlotsPerMetricAndKeyWithCategoricalX) {
  Fixture f;
  f.plan.runs[3].values[0].second = f.plan.runs[4].values[0].second =
      f.plan.runs[5].values[0].second = "high";
  const std::vector<NamedPlot> plots = MakePlots(f.plan, ReadResults(f.dir, f.plan));
  ASSERT_EQ(plots.size(), 3u);  // ate.estimate_m, rpe, extra against the one key
  EXPECT_EQ(plots[0].data.x_categories, (std::vector<std::string>{"0.1", "high"}));
  ASSERT_EQ(plots[0].data.series.size(), 1u);
  const PlotSeries& s = plots[0].data.series[0];
  EXPECT_EQ(s.dots.size(), 5u);
  ASSERT_EQ(s.mean.size(), 2u);
  EXPECT_NEAR(s.mean[0].second, 7.0 / 3.0, 1e-15);
  EXPECT_EQ(s.mean[1].first, 1.0);
  EXPECT_NEAR(s.mean[1].second, 0.375, 1e-15);
}

TEST(SweepReportTest, Base64MatchesRfc4648AndTheReportEmbedsImages) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64(std::string("\xff\x00\x10", 3)), "/wAQ");
  Table t;
  t.header = {"a<b"};
  t.rows = {{"1&2"}, {"0.7330193359999999"}};
  const std::string html = ReportHtml("r", t, t, {{"plot", "foo"}});
  EXPECT_NE(html.find("<th>a&lt;b</th>"), std::string::npos);
  EXPECT_NE(html.find("<td>1&amp;2</td>"), std::string::npos);
  EXPECT_NE(html.find("<td title=\"0.7330193359999999\">0.733019</td>"), std::string::npos);
  EXPECT_NE(html.find("src=\"data:image/png;base64,Zm9v\""), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
}

}  // namespace
}  // namespace ceilsim::sweep
