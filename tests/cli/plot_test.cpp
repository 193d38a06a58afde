// Figures and reports: `skein plot`, `--plot`, report.html, and progress on stderr.
// The plotting tests need Debian's python3-matplotlib (scripts/setup installs it).
#include <fstream>
#include <regex>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "framework_support.hpp"

namespace skein {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using testing::run_skein;

using testing::kPaperSim2;
const std::string kPaperSim3 = testing::source_path("scenarios/paper-sim3.yaml");

// Every file report.html refers to (src= and href=, relative), checked to exist.
void expect_every_reference_exists(const fs::path& directory) {
  const std::string html = testing::read_text(directory / "report.html");
  ASSERT_THAT(html, HasSubstr("<!DOCTYPE html>"));
  const std::regex reference(R"re((?:src|href)="([^"]+)")re");
  int count = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), reference);
       it != std::sregex_iterator(); ++it) {
    const std::string target = (*it)[1];
    EXPECT_THAT(target, Not(HasSubstr("://"))) << "report.html must not need a network";
    EXPECT_TRUE(fs::exists(directory / target)) << directory / target;
    ++count;
  }
  EXPECT_GT(count, 0);
}

std::set<std::string> files_in(const fs::path& directory) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(directory)) {
    names.insert(entry.path().filename().string());
  }
  return names;
}

TEST(Plot, ARunWithPlotLeavesEveryFigureAndAReportThatFindsThem) {
  testing::TempDir dir;
  const auto out = dir / "sim3";
  const auto result = run_skein("run " + kPaperSim3 + " --set duration_s=30 --out " + out.string() +
                                " --plot --quiet");
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("figures/"));
  // A mission on its orbit has every run figure.
  std::set<std::string> expected{"figures.json"};
  for (const char* stem : {"trajectories_2d", "trajectories_3d", "tracking_error",
                           "distance_to_leader", "summed_error", "speed"}) {
    expected.insert(std::string(stem) + ".png");
    expected.insert(std::string(stem) + ".svg");
  }
  EXPECT_EQ(files_in(out / "figures"), expected);
  for (const auto& name : expected) EXPECT_GT(fs::file_size(out / "figures" / name), 1000u);
  expect_every_reference_exists(out);
  const std::string html = testing::read_text(out / "report.html");
  EXPECT_THAT(html, HasSubstr("figures/tracking_error.png"));
  EXPECT_THAT(html, HasSubstr("paper Fig. 7"));  // the caption
  EXPECT_THAT(html, HasSubstr("stable_time_s"));
  EXPECT_THAT(html, HasSubstr("name: paper-sim3"));         // the scenario as run
  EXPECT_THAT(html, HasSubstr("skein run " + kPaperSim3));  // the reproducing command
}

TEST(Plot, ARunWithoutPlotHasAReportAndNeverStartsPython) {
  testing::TempDir dir;
  const auto out = dir / "sim2";
  const auto result = run_skein("run " + kPaperSim2 + " --set duration_s=5 --out " + out.string(),
                                "SKEIN_PYTHON=/nonexistent/python3");
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_FALSE(fs::exists(out / "figures"));
  EXPECT_THAT(testing::read_text(out / "report.html"), HasSubstr("No figures yet"));
  expect_every_reference_exists(out);

  // Plotting it afterwards adds the figures; a plain run has no orbit, so no Fig. 7.
  const auto plotted = run_skein("plot " + out.string());
  ASSERT_EQ(plotted.status, 0) << plotted.err;
  EXPECT_EQ(plotted.out, (out / "report.html").string() + "\n");
  EXPECT_TRUE(fs::exists(out / "figures" / "summed_error.svg"));
  EXPECT_FALSE(fs::exists(out / "figures" / "tracking_error.png"));
  expect_every_reference_exists(out);
}

TEST(Plot, CompareDirectoriesGetTheirFiguresAndTogetherTheFleetSizeFigure) {
  testing::TempDir dir;
  std::vector<fs::path> outs;
  for (const std::string n : {"5", "10"}) {
    const auto out = dir / ("t7-" + n);
    const auto result =
        run_skein("compare " + testing::source_path("scenarios/table7-" + n + ".yaml") +
                  " --solvers de,pre-dmpc-de --set duration_s=6 --curve-step 2 --quiet --out " +
                  out.string() + (n == "5" ? " --plot" : ""));
    ASSERT_EQ(result.status, 0) << result.err;
    outs.push_back(out);
  }
  for (const char* stem : {"convergence", "iterations_to_best", "step_times"}) {
    EXPECT_TRUE(fs::exists(outs[0] / "figures" / (std::string(stem) + ".png"))) << stem;
  }
  EXPECT_FALSE(fs::exists(outs[0] / "figures" / "fleet_size.png"));
  expect_every_reference_exists(outs[0]);
  EXPECT_THAT(testing::read_text(outs[0] / "report.html"), HasSubstr("runs/de-seed1/report.html"));
  // compare --plot also draws every run it links to.
  EXPECT_TRUE(fs::exists(outs[0] / "runs" / "de-seed1" / "figures" / "trajectories_2d.png"));
  expect_every_reference_exists(outs[0] / "runs" / "de-seed1");

  const auto together = run_skein("plot " + outs[0].string() + " " + outs[1].string());
  ASSERT_EQ(together.status, 0) << together.err;
  for (const auto& out : outs) {
    EXPECT_TRUE(fs::exists(out / "figures" / "fleet_size.svg")) << out;
    expect_every_reference_exists(out);
  }
}

TEST(Plot, AMalformedOrPartialDirectoryIsRefusedWithItsReason) {
  testing::TempDir dir;
  const auto out = dir / "run";
  ASSERT_EQ(
      run_skein("run " + kPaperSim2 + " --set duration_s=2 --quiet --out " + out.string()).status,
      0);

  const auto missing = run_skein("plot " + (dir / "nowhere").string());
  EXPECT_EQ(missing.status, 2);
  EXPECT_THAT(missing.err, HasSubstr("nowhere: not a directory"));

  fs::create_directories(dir / "empty");
  const auto empty = run_skein("plot " + (dir / "empty").string());
  EXPECT_EQ(empty.status, 2);
  EXPECT_THAT(empty.err, HasSubstr("neither a run directory (summary.json) nor a compare "
                                   "directory (compare.csv)"));

  fs::copy(out, dir / "partial", fs::copy_options::recursive);
  fs::remove(dir / "partial" / "trajectories.csv");
  const auto partial = run_skein("plot " + (dir / "partial").string());
  EXPECT_EQ(partial.status, 2);
  EXPECT_THAT(partial.err, HasSubstr("an incomplete run directory (no trajectories.csv)"));

  fs::copy(out, dir / "cut", fs::copy_options::recursive);
  {
    std::ofstream append(dir / "cut" / "trajectories.csv", std::ios::app);
    append << "2.1,0,uav1,1\n";  // a row cut short
  }
  const auto cut = run_skein("plot " + (dir / "cut").string());
  EXPECT_EQ(cut.status, 2);
  EXPECT_THAT(cut.err, HasSubstr("trajectories.csv:107: 4 fields, the header has 9"));

  fs::copy(out, dir / "bad-json", fs::copy_options::recursive);
  {
    std::ofstream summary(dir / "bad-json" / "summary.json");
    summary << "{\"scenario\": ";
  }
  const auto bad = run_skein("plot " + (dir / "bad-json").string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_THAT(bad.err, HasSubstr("summary.json"));
  EXPECT_THAT(bad.err, HasSubstr("not valid JSON"));

  fs::copy(out, dir / "bad-agent", fs::copy_options::recursive);
  {
    std::ofstream trajectories(dir / "bad-agent" / "trajectories.csv");
    trajectories << "time_s,agent,name,x_m\n0,first,uav1,0\n";
  }
  const auto agent = run_skein("plot " + (dir / "bad-agent").string());
  EXPECT_EQ(agent.status, 2);
  EXPECT_THAT(agent.err, HasSubstr("trajectories.csv:2: agent 'first' is not an id"));

  // A compare-problems directory is not plotted; its reference run is.
  const auto problems = dir / "problems";
  ASSERT_EQ(run_skein("compare-problems " + kPaperSim2 +
                      " --solvers de --set duration_s=1 --quiet"
                      " --out " +
                      problems.string())
                .status,
            0);
  const auto refused = run_skein("plot " + problems.string());
  EXPECT_EQ(refused.status, 2);
  EXPECT_THAT(refused.err, HasSubstr("a compare-problems directory"));
  EXPECT_THAT(refused.err, HasSubstr((problems / "reference").string()));
}

TEST(Report, ShowsSeedsInFullAndACommandAShellCanRunAsIs) {
  testing::TempDir dir;
  const auto out = dir / "odd name";
  const auto result = run_skein("run " + kPaperSim2 +
                                " --seed 1234567 --set 'name=a|b' "
                                "--set duration_s=1 --quiet --out '" +
                                out.string() + "'");
  ASSERT_EQ(result.status, 0) << result.err;
  const std::string html = testing::read_text(out / "report.html");
  EXPECT_THAT(html, HasSubstr("<tr><th>seed</th><td>1234567</td></tr>"));
  EXPECT_THAT(html, HasSubstr("--set 'name=a|b'"));
  EXPECT_THAT(html, HasSubstr("--out '" + out.string() + "'"));
}

TEST(Plot, WithoutMatplotlibItSaysWhatToInstallAndRunsNothing) {
  testing::TempDir dir;
  // A Python that cannot import matplotlib.
  const auto python = dir / "python3";
  {
    std::ofstream script(python);
    script << "#!/bin/sh\nexit 1\n";
  }
  fs::permissions(python, fs::perms::owner_all);
  const std::string environment = "SKEIN_PYTHON=" + python.string();
  const auto out = dir / "run";
  const auto result = run_skein(
      "run " + kPaperSim2 + " --set duration_s=2 --out " + out.string() + " --plot", environment);
  EXPECT_EQ(result.status, 2);
  EXPECT_THAT(result.err, HasSubstr("install Debian's python3-matplotlib"));
  EXPECT_FALSE(fs::exists(out)) << "the run must not start without its plotter";

  ASSERT_EQ(
      run_skein("run " + kPaperSim2 + " --set duration_s=2 --quiet --out " + out.string()).status,
      0);
  const auto plot = run_skein("plot " + out.string(), environment);
  EXPECT_EQ(plot.status, 2);
  EXPECT_THAT(plot.err, HasSubstr("apt-get install python3-matplotlib"));
}

TEST(Progress, GoesToStderrAndNeverToStdout) {
  testing::TempDir dir;
  const auto shown = run_skein("run " + kPaperSim2 + " --set duration_s=3 --progress --out " +
                               (dir / "a").string());
  ASSERT_EQ(shown.status, 0) << shown.err;
  EXPECT_THAT(shown.err, HasSubstr("paper-sim2: step 30/30, t = 3.0 s, elapsed"));
  EXPECT_THAT(shown.out, Not(HasSubstr("step 30/30")));
  EXPECT_THAT(shown.out, Not(HasSubstr("elapsed")));
  EXPECT_THAT(shown.out, HasSubstr("scenario    paper-sim2"));

  const auto quiet =
      run_skein("run " + kPaperSim2 + " --set duration_s=3 --quiet --out " + (dir / "b").string());
  ASSERT_EQ(quiet.status, 0);
  EXPECT_EQ(quiet.err, "");
  // Progress is a terminal's: not shown to a pipe unless asked for.
  const auto piped =
      run_skein("run " + kPaperSim2 + " --set duration_s=3 --out " + (dir / "c").string());
  EXPECT_EQ(piped.err, "");
  // A comparison shows each run's progress, labelled, on stderr only.
  const auto compared =
      run_skein("compare " + kPaperSim2 + " --solvers de,pso --set duration_s=2 --progress --out " +
                (dir / "e").string());
  ASSERT_EQ(compared.status, 0) << compared.err;
  EXPECT_THAT(compared.err, HasSubstr("compare: de seed 1 (1/2): step 20/20"));
  EXPECT_THAT(compared.err, HasSubstr("compare: pso seed 1 (2/2): step 20/20"));
  EXPECT_THAT(compared.out, Not(HasSubstr("step 20/20")));
  const auto both =
      run_skein("run " + kPaperSim2 + " --quiet --progress --out " + (dir / "d").string());
  EXPECT_EQ(both.status, 2);
  EXPECT_THAT(both.err, HasSubstr("excludes"));
}

}  // namespace
}  // namespace skein
