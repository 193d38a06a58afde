// `skein compare`: one scenario, several solvers and seeds, one compare directory.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "framework_support.hpp"

namespace skein {
namespace {

using ::testing::HasSubstr;
using testing::run_skein;

const std::string kRendezvous = testing::source_path("scenarios/rendezvous-4.yaml");
using testing::kPaperSim2;

// Each entry runs with its own options: braces give exactly those, a plain name the
// scenario's (rendezvous-4 runs de with max_generations 200), and a --set option goes
// only to the backends that have it, the others named in a note.
TEST(Compare, EachSolverRunsWithItsOwnOptions) {
  testing::TempDir dir;
  const auto out = dir / "cmp";
  const auto result = run_skein("compare " + kRendezvous +
                                " --solvers 'de{crossover_rate: 0.9, max_generations: 50},de,"
                                "nlopt:slsqp' --set duration_s=2 --set solver.options.population=20"
                                " --set solver.options.crossover_rate=0.8 --out " +
                                out.string());
  ASSERT_EQ(result.status, 0) << result.err;
  const std::string note =
      "--set solver.options.crossover_rate=0.8 skipped for nlopt:slsqp, which has no option "
      "'crossover_rate'";
  EXPECT_THAT(result.err, HasSubstr("skein: note: " + note));
  EXPECT_THAT(testing::read_text(out / "compare.md"), HasSubstr("Note: " + note + "."));
  const auto csv = testing::read_csv(out / "compare.csv");
  ASSERT_EQ(csv.rows.size(), 3u);
  EXPECT_EQ(csv.at(0, "solver"), "de{crossover_rate: 0.9, max_generations: 50}");
  EXPECT_EQ(csv.at(0, "mean_iterations"), "50");
  EXPECT_EQ(csv.at(1, "mean_iterations"), "200");
  const auto options = [&](const std::string& run) {
    return nlohmann::json::parse(
        testing::read_text(out / "runs" / run / "summary.json"))["solver_options"];
  };
  // --set applies after the entry, as it does after --solver.
  EXPECT_EQ(
      options("de.crossover_rate-0.9.max_generations-50-seed7"),
      nlohmann::json({{"crossover_rate", "0.8"}, {"max_generations", "50"}, {"population", "20"}}));
  EXPECT_EQ(options("de-seed7"),
            nlohmann::json(
                {{"crossover_rate", "0.8"}, {"max_generations", "200"}, {"population", "20"}}));
  EXPECT_EQ(options("nlopt-slsqp-seed7"), nlohmann::json({{"population", "20"}}));
  const auto nlopt_command = nlohmann::json::parse(testing::read_text(
      out / "runs" / "nlopt-slsqp-seed7" / "summary.json"))["command"]
                                 .get<std::string>();
  EXPECT_THAT(nlopt_command, ::testing::Not(HasSubstr("crossover_rate")));
}

// Without --solvers, compare runs the scenario's compare.solvers; with neither it says
// what to give.
TEST(Compare, RunsTheScenariosListWithoutSolversFlag) {
  testing::TempDir dir;
  std::string text = testing::read_text(kRendezvous);
  text.replace(text.find("network:"), 8,
               "compare: {solvers: [{name: de, options: {max_generations: 20}}, pso]}\nnetwork:");
  testing::write_text(dir / "s.yaml", text);
  const auto result = run_skein("compare " + (dir / "s.yaml").string() +
                                " --set duration_s=1 --out " + (dir / "cmp").string());
  ASSERT_EQ(result.status, 0) << result.err;
  const auto csv = testing::read_csv(dir / "cmp" / "compare.csv");
  ASSERT_EQ(csv.rows.size(), 2u);
  EXPECT_EQ(csv.at(0, "solver"), "de{max_generations: 20}");
  EXPECT_EQ(csv.at(0, "mean_iterations"), "20");
  EXPECT_EQ(csv.at(1, "solver"), "pso");
  const auto none = run_skein("compare " + kRendezvous + " --out " + (dir / "none").string());
  EXPECT_EQ(none.status, 2);
  EXPECT_THAT(none.err, HasSubstr("skein compare needs --solvers, or a compare.solvers list in"));
  EXPECT_FALSE(std::filesystem::exists(dir / "none"));
}

TEST(Compare, BadSolverEntriesStopItBeforeAnyRun) {
  testing::TempDir dir;
  for (const std::string& entries : {std::string("'de{bogus: 1},pso'"), std::string("'de,,pso'"),
                                     std::string("'de{population: 30'"),
                                     std::string("'de{population: 30},de{ population: 30}'")}) {
    const auto result = run_skein("compare " + kRendezvous + " --solvers " + entries + " --out " +
                                  (dir / "cmp").string());
    EXPECT_EQ(result.status, 2) << entries;
    EXPECT_THAT(result.err, HasSubstr("skein: error: ")) << entries;
    EXPECT_FALSE(std::filesystem::exists(dir / "cmp")) << entries;
  }
}

TEST(Compare, WritesOneRowAndOneRunDirectoryPerSolverAndSeed) {
  testing::TempDir dir;
  const auto out = dir / "cmp";
  const auto result = run_skein("compare " + kRendezvous +
                                " --solvers de,pso --runs 2 --seed 7 --curve-step 2"
                                " --set duration_s=3 --out " +
                                out.string());
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_EQ(result.err, "");  // progress goes to stderr only on a terminal
  EXPECT_THAT(result.out, HasSubstr("# Comparison: rendezvous-4"));
  EXPECT_THAT(result.out, HasSubstr("outputs: " + out.string()));

  const auto csv = testing::read_csv(out / "compare.csv");
  ASSERT_EQ(csv.rows.size(), 4u);
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"de", "7"}, {"de", "8"}, {"pso", "7"}, {"pso", "8"}};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(csv.at(i, "solver"), expected[i].first);
    EXPECT_EQ(csv.at(i, "seed"), expected[i].second);
    EXPECT_EQ(csv.at(i, "agents"), "4");
    EXPECT_EQ(csv.at(i, "failed"), "0");
    EXPECT_GT(std::stod(csv.at(i, "mean_iterations_to_best")), 0.0);
    EXPECT_LE(std::stod(csv.at(i, "mean_iterations_to_best")),
              std::stod(csv.at(i, "mean_iterations")));
    const auto run = out / "runs" / (expected[i].first + "-seed" + expected[i].second);
    const auto summary = nlohmann::json::parse(testing::read_text(run / "summary.json"));
    EXPECT_EQ(summary["solver"], expected[i].first);
    EXPECT_EQ(summary["seed"].get<int>(), std::stoi(expected[i].second));
    EXPECT_THAT(summary["command"].get<std::string>(),
                HasSubstr("--solver " + expected[i].first + " --seed " + expected[i].second));
  }
  // Different seeds are different runs.
  EXPECT_NE(csv.at(0, "mean_iterations_to_best"), csv.at(1, "mean_iterations_to_best"));

  const auto curve = testing::read_csv(out / "compare_curve.csv");
  ASSERT_FALSE(curve.rows.empty());
  EXPECT_EQ(curve.at(0, "solver"), "de");
  EXPECT_EQ(curve.at(0, "step"), "2");
  EXPECT_EQ(curve.at(0, "generation"), "0");
  const auto md = testing::read_text(out / "compare.md");
  EXPECT_THAT(md, HasSubstr("Command: `skein compare "));
  EXPECT_THAT(md, ::testing::ContainsRegex("\\| de \\| [0-9.]+ \\| [0-9.]+ \\|"));
  EXPECT_THAT(md, HasSubstr("## Convergence at local solve 2 of each agent (Fig. 9a)"));
  EXPECT_THAT(md, HasSubstr("objective evaluations for nlopt:*"));
}

TEST(Compare, TheSameSeedsGiveTheSameComparison) {
  testing::TempDir dir;
  for (const char* name : {"a", "b"}) {
    const auto result =
        run_skein("compare " + kRendezvous + " --solvers shade --runs 1 --set duration_s=2 --out " +
                  (dir / name).string());
    ASSERT_EQ(result.status, 0) << result.err;
  }
  EXPECT_EQ(testing::read_text(dir / "a" / "compare_curve.csv"),
            testing::read_text(dir / "b" / "compare_curve.csv"));
  EXPECT_EQ(testing::read_text(dir / "a" / "runs" / "shade-seed1" / "trajectories.csv"),
            testing::read_text(dir / "b" / "runs" / "shade-seed1" / "trajectories.csv"));
}

TEST(Compare, AFormationComparisonPrintsThePapersFiguresBesideOurs) {
  testing::TempDir dir;
  const auto out = dir / "cmp";
  const auto result =
      run_skein("compare " + kPaperSim2 +
                " --solvers de,pre-dmpc-de,shade --set duration_s=3 --out " + out.string());
  ASSERT_EQ(result.status, 0) << result.err;
  const auto md = testing::read_text(out / "compare.md");
  EXPECT_THAT(md, HasSubstr("formed at (s)"));
  EXPECT_THAT(md, HasSubstr("| de | ~200 | >= 14 | 82 |"));
  EXPECT_THAT(md, HasSubstr("| pre-dmpc-de | < 150 | 12.5 | 51 |"));
  EXPECT_THAT(md, HasSubstr("| shade | ~170 (baselines) | >= 14 | 61 |"));
  EXPECT_THAT(md, HasSubstr("shade stands in for HHDE"));
  EXPECT_THAT(md, ::testing::ContainsRegex("pre-dmpc-de reaches its best after -?[0-9.]+ % "
                                           "fewer iterations than de on average \\(published: "
                                           "16-30 %\\)"));
  const auto csv = testing::read_csv(out / "compare.csv");
  EXPECT_GE(csv.column("final_summed_error_m"), 0);
}

TEST(Compare, SolverNamesWithAColonMakePlainDirectoryNames) {
  testing::TempDir dir;
  const auto result = run_skein("compare " + kRendezvous +
                                " --solvers nlopt:slsqp --seed 1 --set duration_s=1 --out " +
                                (dir / "cmp").string());
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "cmp" / "runs" / "nlopt-slsqp-seed1" / "summary.json"));
  EXPECT_EQ(testing::read_csv(dir / "cmp" / "compare.csv").at(0, "solver"), "nlopt:slsqp");
  // The paper's figures and the formation's columns belong to the formation plugin.
  const auto md = testing::read_text(dir / "cmp" / "compare.md");
  EXPECT_THAT(md, ::testing::Not(HasSubstr("paper")));
  EXPECT_THAT(md, ::testing::Not(HasSubstr("formed at")));
  EXPECT_THAT(md, HasSubstr("| solver | iterations to best | iterations run | closest pair"));
}

TEST(Compare, BadInputExitsTwoAndWritesNothing) {
  testing::TempDir dir;
  const auto out = dir / "cmp";
  const auto unknown =
      run_skein("compare " + kRendezvous + " --solvers de,simplex --out " + out.string());
  EXPECT_EQ(unknown.status, 2);
  EXPECT_THAT(unknown.err, HasSubstr("unknown solver 'simplex'; valid solvers: de"));
  EXPECT_EQ(std::count(unknown.err.begin(), unknown.err.end(), '\n'), 1) << unknown.err;
  EXPECT_FALSE(std::filesystem::exists(out));

  const auto bad_key = run_skein("compare " + kRendezvous +
                                 " --solvers de --set horizon.steps=five --out " + out.string());
  EXPECT_EQ(bad_key.status, 2);
  EXPECT_THAT(bad_key.err, HasSubstr("key 'horizon.steps': expected an integer, got 'five'"));
  EXPECT_FALSE(std::filesystem::exists(out));

  EXPECT_EQ(run_skein("compare " + kRendezvous + " --solvers de --runs 0").status, 2);
  EXPECT_EQ(run_skein("compare " + kRendezvous).status, 2);  // --solvers is required
  EXPECT_EQ(run_skein("compare " + kRendezvous + " --solvers , --out " + out.string()).status, 2);
  EXPECT_FALSE(std::filesystem::exists(out));
}

// `skein compare-problems`: the reference steers, every listed solver answers the same
// problems; the reference rows are the run's own solves.
TEST(CompareProblems, EverySolverAnswersEverySampledProblem) {
  testing::TempDir dir;
  const auto out = dir / "problems";
  const auto result = run_skein("compare-problems " + kPaperSim2 +
                                " --reference pre-dmpc-de --solvers de,nlopt:lbfgs --every 2"
                                " --set duration_s=3 --out " +
                                out.string());
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_EQ(result.err, "");
  EXPECT_THAT(result.out, HasSubstr("# paper-sim2: solvers on the same local problems"));
  EXPECT_THAT(result.out, HasSubstr("| nlopt:lbfgs | 15/15 |"));

  // Steps 0, 2, 4 of 6 (3 s at 0.5 s), 5 agents, three answers each.
  const auto csv = testing::read_csv(out / "problems.csv");
  ASSERT_EQ(csv.rows.size(), 3u * 5u * 3u);
  const auto stats = testing::read_csv(out / "reference" / "solver_stats.csv");
  for (std::size_t r = 0; r < csv.rows.size(); r += 3) {
    const int step = std::stoi(csv.at(r, "step"));
    EXPECT_EQ(step % 2, 0);
    EXPECT_EQ(csv.at(r, "solver"), "pre-dmpc-de (reference)");
    EXPECT_EQ(csv.at(r + 1, "solver"), "de");
    EXPECT_EQ(csv.at(r + 2, "solver"), "nlopt:lbfgs");
    // The reference row is the applied solve of that step and agent.
    bool found = false;
    for (std::size_t s = 0; s < stats.rows.size(); ++s) {
      if (stats.at(s, "step") == csv.at(r, "step") && stats.at(s, "agent") == csv.at(r, "agent")) {
        EXPECT_EQ(std::stod(stats.at(s, "cost")), std::stod(csv.at(r, "cost")));
        found = true;
      }
    }
    EXPECT_TRUE(found) << "step " << step;
    // The best answer to each problem has excess 0; none is below it.
    double least = 1e300;
    for (std::size_t k = r; k < r + 3; ++k) {
      const double excess = std::stod(csv.at(k, "excess"));
      EXPECT_GE(excess, 0.0);
      least = std::min(least, excess);
    }
    EXPECT_EQ(least, 0.0);
  }
  EXPECT_TRUE(std::filesystem::exists(out / "problems.md"));
  EXPECT_TRUE(std::filesystem::exists(out / "reference" / "summary.json"));
}

TEST(CompareProblems, ASolverThatCannotTakeTheProblemIsRefusedBeforeAnythingRuns) {
  testing::TempDir dir;
  const auto out = dir / "problems";
  const auto result = run_skein("compare-problems " + kPaperSim2 +
                                " --reference nlopt:slsqp --solvers ipopt,nlopt:lbfgs"
                                " --set problem.collision=constraint --out " +
                                out.string());
  EXPECT_EQ(result.status, 2);
  EXPECT_THAT(result.err, HasSubstr("solver 'nlopt:lbfgs' cannot take constraints"));
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(run_skein("compare-problems " + kPaperSim2 + " --solvers simplex --out " + out.string())
                .status,
            2);
  EXPECT_EQ(run_skein("compare-problems " + kPaperSim2 + " --solvers de --every 0").status, 2);
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace skein
