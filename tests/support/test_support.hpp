#pragma once
// Helpers shared by the test suites: test functions, temporary directories, CSV
// reading and running the `skein` binary.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <gtest/gtest.h>

#include "skein/framework/optimization/constrained_function_problem.hpp"
#include "skein/framework/loop/dmpc_loop.hpp"
#include "skein/framework/error.hpp"
#include "skein/framework/optimization/differentiable_function_problem.hpp"
#include "skein/framework/optimization/function_problem.hpp"
#include "skein/framework/loop/run_record.hpp"
#include "skein/scenario/scenario_run.hpp"
#include "skein/plugins/builtin_plugins.hpp"
#include "skein/solvers/builtin_solvers.hpp"

namespace skein::testing {

// Loop settings from the four numbers most tests vary; the rest keep their defaults.
inline LoopSettings loop_settings(double base_period_s, double duration_s, std::uint64_t seed,
                                  int threads) {
  LoopSettings settings;
  settings.base_period_s = base_period_s;
  settings.duration_s = duration_s;
  settings.seed = seed;
  settings.threads = threads;
  return settings;
}

// What the loop tells a controller it heard (ControlInput::heard) when it hands it these
// predictions.
inline std::vector<NeighbourWord> words_of(const std::vector<NeighbourPrediction>& neighbours) {
  std::vector<NeighbourWord> words;
  for (const auto& n : neighbours) words.push_back({n.agent_id, n.mode, n.age_s});
  return words;
}

// The InputError message that `action` throws ("no error" if none).
template <class Action>
std::string error_of(Action action) {
  try {
    action();
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

inline FunctionProblem sphere(int dim, double bound = 5.0) {
  return FunctionProblem(
      "sphere-" + std::to_string(dim), Eigen::VectorXd::Constant(dim, -bound),
      Eigen::VectorXd::Constant(dim, bound),
      [](const Eigen::Ref<const Eigen::VectorXd>& x) { return x.squaredNorm(); });
}

inline FunctionProblem rosenbrock(int dim) {
  return FunctionProblem("rosenbrock-" + std::to_string(dim), Eigen::VectorXd::Constant(dim, -5.0),
                         Eigen::VectorXd::Constant(dim, 10.0),
                         [](const Eigen::Ref<const Eigen::VectorXd>& x) {
                           double sum = 0.0;
                           for (Eigen::Index i = 0; i + 1 < x.size(); ++i) {
                             const double a = x[i + 1] - x[i] * x[i];
                             const double b = 1.0 - x[i];
                             sum += 100.0 * a * a + b * b;
                           }
                           return sum;
                         });
}

// Rastrigin on the usual box [-5.12, 5.12]^dim: optimum 0 at the origin, a local
// minimum near every integer point.
inline FunctionProblem rastrigin(int dim) {
  return FunctionProblem("rastrigin-" + std::to_string(dim), Eigen::VectorXd::Constant(dim, -5.12),
                         Eigen::VectorXd::Constant(dim, 5.12),
                         [](const Eigen::Ref<const Eigen::VectorXd>& x) {
                           constexpr double two_pi = 6.283185307179586;
                           double sum = 10.0 * static_cast<double>(x.size());
                           for (Eigen::Index i = 0; i < x.size(); ++i) {
                             sum += x[i] * x[i] - 10.0 * std::cos(two_pi * x[i]);
                           }
                           return sum;
                         });
}

// Sphere and Rosenbrock written once for any scalar, with exact derivatives, for the
// gradient backends.
struct RosenbrockFunction {
  template <class Vector>
  typename Vector::Scalar operator()(const Vector& x) const {
    using T = typename Vector::Scalar;
    T sum = constant_like(x[0], 0.0);
    for (Eigen::Index i = 0; i + 1 < x.size(); ++i) {
      const T a = x[i + 1] - x[i] * x[i];
      const T b = 1.0 - x[i];
      sum += 100.0 * a * a + b * b;
    }
    return sum;
  }
};
struct SphereFunction {
  template <class Vector>
  typename Vector::Scalar operator()(const Vector& x) const {
    return x.squaredNorm();
  }
};
inline DifferentiableFunctionProblem<RosenbrockFunction> smooth_rosenbrock(int dim) {
  return {"rosenbrock-" + std::to_string(dim), Eigen::VectorXd::Constant(dim, -5.0),
          Eigen::VectorXd::Constant(dim, 10.0), RosenbrockFunction{}};
}
// Offset so that the box's middle (where local backends start) is not the optimum.
struct ShiftedSphereFunction {
  template <class Vector>
  typename Vector::Scalar operator()(const Vector& x) const {
    using T = typename Vector::Scalar;
    T sum = constant_like(x[0], 0.0);
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      const T d = x[i] - 1.0;
      sum += d * d;
    }
    return sum;
  }
};
inline DifferentiableFunctionProblem<ShiftedSphereFunction> smooth_sphere(int dim) {
  return {"sphere-" + std::to_string(dim), Eigen::VectorXd::Constant(dim, -5.0),
          Eigen::VectorXd::Constant(dim, 5.0), ShiftedSphereFunction{}};
}

// HS071 (Hock and Schittkowski problem 71), Ipopt's own example: min x1 x4 (x1 + x2 +
// x3) + x3 over [1, 5]^4 with x1 x2 x3 x4 >= 25 and sum x_i^2 = 40. Optimum 17.0140173
// at (1, 4.7429994, 3.8211503, 1.3794082); the classic start is (1, 5, 5, 1).
struct Hs071Objective {
  template <class Vector>
  typename Vector::Scalar operator()(const Vector& x) const {
    return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
  }
};
struct Hs071Constraints {
  template <class Vector>
  VectorX<typename Vector::Scalar> operator()(const Vector& x) const {
    VectorX<typename Vector::Scalar> c(2);
    c[0] = 25.0 - x[0] * x[1] * x[2] * x[3];
    c[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] - 40.0;
    return c;
  }
};
inline ConstrainedFunctionProblem<Hs071Objective, Hs071Constraints> hs071(double tolerance = 1e-6) {
  return {"hs071",
          Eigen::VectorXd::Constant(4, 1.0),
          Eigen::VectorXd::Constant(4, 5.0),
          Hs071Objective{},
          Hs071Constraints{},
          1,
          1,
          tolerance};
}
inline const Eigen::Vector4d kHs071Optimum(1.0, 4.7429994, 3.8211503, 1.3794082);

// NLopt's tutorial problem, inequalities only: min sqrt(x2) with x2 >= (2 x1)^3 and
// x2 >= (1 - x1)^3, optimum sqrt(8/27) = 0.5443311 at (1/3, 8/27), where both bind.
struct TwoCubicsObjective {
  template <class Vector>
  typename Vector::Scalar operator()(const Vector& x) const {
    using std::sqrt;
    return sqrt(x[1]);
  }
};
struct TwoCubicsConstraints {
  template <class Vector>
  VectorX<typename Vector::Scalar> operator()(const Vector& x) const {
    VectorX<typename Vector::Scalar> c(2);
    const auto a = 2.0 * x[0];
    const auto b = 1.0 - x[0];
    c[0] = a * a * a - x[1];
    c[1] = b * b * b - x[1];
    return c;
  }
};
inline ConstrainedFunctionProblem<TwoCubicsObjective, TwoCubicsConstraints> two_cubics() {
  return {"two-cubics",
          Eigen::Vector2d(-1.0, 1e-3),
          Eigen::Vector2d(2.0, 8.0),
          TwoCubicsObjective{},
          TwoCubicsConstraints{},
          2,
          0};
}

// A fresh directory under the system temp dir, removed with the object.
class TempDir {
 public:
  TempDir() {
    std::random_device device;
    path_ = std::filesystem::temp_directory_path() /
            ("skein-test-" + std::to_string(device()) + "-" + std::to_string(device()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
}

// A CSV as skein writes it (RFC 4180 quoting, no newlines inside fields).
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    return -1;
  }
  // The field of row `row` in column `name`; fails the test if there is none.
  std::string at(std::size_t row, const std::string& name) const {
    const int c = column(name);
    if (c < 0 || row >= rows.size() || static_cast<std::size_t>(c) >= rows[row].size()) {
      ADD_FAILURE() << "no field '" << name << "' in row " << row;
      return "";
    }
    return rows[row][static_cast<std::size_t>(c)];
  }
};

inline std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

inline Csv read_csv(const std::filesystem::path& file) {
  Csv csv;
  std::ifstream in(file);
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    auto fields = split_csv_line(line);
    if (first) {
      csv.header = std::move(fields);
      first = false;
    } else {
      csv.rows.push_back(std::move(fields));
    }
  }
  return csv;
}

// The value of a plugin metric of a run, by name (a test failure if there is none).
inline double metric(const RunOutcome& outcome, const std::string& name) {
  for (const auto& m : outcome.metrics) {
    if (m.name == name) return m.value;
  }
  ADD_FAILURE() << "no metric " << name;
  return std::nan("");
}

// A two-agent run of two ticks with one solve, for the files written from a run: numbers
// chosen to test round trips (1/3, -1e-17, 1e300), a name with a comma, a metric not
// reached.
inline RunOutcome small_outcome() {
  RunOutcome outcome;
  outcome.scenario_name = "tiny";
  outcome.scenario_yaml = "name: tiny\n";
  outcome.plugin = "test";
  outcome.solver = "de";
  outcome.solver_options = {{"population", "8"}};
  outcome.seed = 5;
  outcome.base_period_s = 0.1;
  outcome.duration_s = 0.1;
  outcome.horizon = {2, 0.1};
  outcome.network = "all-to-all";
  RunRecord& r = outcome.record;
  r.agents = {{0, "a", "leader", {"x_m", "v_mps"}, {"a_mps2"}},
              {1, "b, the second", "wing", {"x_m", "v_mps"}, {"a_mps2"}}};
  r.times_s = {0.0, 0.1};
  r.states = {{Eigen::Vector2d(0.1, 1.0 / 3.0), Eigen::Vector2d(0.2, 2.0 / 3.0)},
              {Eigen::Vector2d(5.0, -1e-17), Eigen::Vector2d(5.5, 1e300)}};
  r.controls = {{Eigen::VectorXd::Constant(1, 0.7), Eigen::VectorXd::Constant(1, 0.7)},
                {Eigen::VectorXd::Constant(1, -0.2), Eigen::VectorXd::Constant(1, -0.2)}};
  r.positions_m = {{Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0.2, 0, 0)},
                   {Eigen::Vector3d(5.0, 0, 0), Eigen::Vector3d(5.5, 0, 0)}};
  DecisionRecord d;
  d.step = 0;
  d.agent_id = 1;
  d.controller = "mpc";
  SolveResult solve;
  solve.status = SolveStatus::stalled;
  solve.cost = 12.25;
  solve.iterations = 40;
  solve.iterations_to_best = 31;
  solve.evaluations = 328;
  solve.wall_time_s = 0.002;
  d.solve = solve;
  d.events = {"phase: reconfiguration", "orbit_left"};
  r.decisions = {d};
  r.step_wall_times_s = {0.003};
  outcome.metrics = {{"score_m", 1.5, "a score"}, {"never_s", std::nan(""), "not reached"}};
  return outcome;
}

// Whether `text` holds every one of `parts`, each after the one before.
inline ::testing::AssertionResult appear_in_order(const std::string& text,
                                                  const std::vector<std::string>& parts) {
  std::size_t from = 0;
  for (const auto& part : parts) {
    const std::size_t at = text.find(part, from);
    if (at == std::string::npos) {
      return ::testing::AssertionFailure()
             << "'" << part << "' not found" << (from > 0 ? " after the parts before it" : "");
    }
    from = at + part.size();
  }
  return ::testing::AssertionSuccess();
}

struct CommandResult {
  int status = -1;
  std::string out;
  std::string err;
};

// Whether two runs recorded the same thing to the bit: every tick's time, every agent's
// state, control and position at every tick, and every decision in order with its
// solver's statistics. Only wall-clock times may differ. Says where the first
// difference is.
inline ::testing::AssertionResult same_run(const RunRecord& a, const RunRecord& b) {
  const auto same = [](const auto& x, const auto& y) {
    if (x.rows() != y.rows() || x.cols() != y.cols()) return false;
    // NaN where both have NaN is the same record.
    return ((x.array() == y.array()) || (x.array().isNaN() && y.array().isNaN())).all();
  };
  const auto differ = [](const std::string& what) {
    return ::testing::AssertionFailure() << what << " differs";
  };
  // The first tick at which agent i's series differ, or -1.
  const auto first_difference = [&](const auto& xs, const auto& ys) -> long {
    if (xs.size() != ys.size()) return 0;
    for (int t = 0; t < static_cast<int>(xs.size()); ++t) {
      if (!same(xs[t], ys[t])) return static_cast<long>(t);
    }
    return -1;
  };
  if (a.agent_count() != b.agent_count()) return differ("the agent count");
  if (a.times_s != b.times_s) return differ("the tick times");
  for (int i = 0; i < a.agent_count(); ++i) {
    const std::string agent = " of agent " + std::to_string(i) + " at tick ";
    if (const long t = first_difference(a.states[i], b.states[i]); t >= 0) {
      return differ("the state" + agent + std::to_string(t));
    }
    if (const long t = first_difference(a.controls[i], b.controls[i]); t >= 0) {
      return differ("the control" + agent + std::to_string(t));
    }
    if (const long t = first_difference(a.positions_m[i], b.positions_m[i]); t >= 0) {
      return differ("the position" + agent + std::to_string(t));
    }
  }
  if (a.step_times_s != b.step_times_s) return differ("the decision-step times");
  if (a.decisions.size() != b.decisions.size()) return differ("the number of decisions");
  for (std::size_t k = 0; k < a.decisions.size(); ++k) {
    const DecisionRecord& x = a.decisions[k];
    const DecisionRecord& y = b.decisions[k];
    const std::string where = "decision " + std::to_string(k) + " (agent " +
                              std::to_string(x.agent_id) + ", step " + std::to_string(x.step) +
                              "): ";
    if (x.agent_id != y.agent_id || x.step != y.step || x.time_s != y.time_s) {
      return differ(where + "whose decision it is");
    }
    if (x.controller != y.controller || x.fell_back != y.fell_back || x.events != y.events) {
      return differ(where + "the controller, fallback or events");
    }
    if (x.solve.has_value() != y.solve.has_value()) return differ(where + "whether a solver ran");
    if (!x.solve) continue;
    const SolveResult& r = *x.solve;
    const SolveResult& s = *y.solve;
    if (r.status != s.status || r.message != s.message)
      return differ(where + "the status or message");
    if (!same(r.best, s.best) || r.cost != s.cost) return differ(where + "the answer or its cost");
    if (r.iterations != s.iterations || r.iterations_to_best != s.iterations_to_best ||
        r.evaluations != s.evaluations) {
      return differ(where + "the iteration or evaluation counts");
    }
    if (r.best_cost_log != s.best_cost_log) return differ(where + "the log");
    if (r.constraint_violation != s.constraint_violation) return differ(where + "the violation");
    if (!same(r.final_population, s.final_population))
      return differ(where + "the final population");
  }
  return ::testing::AssertionSuccess();
}

// Runs the skein binary with `arguments` (shell words), capturing stdout and stderr;
// `environment` ("NAME=value ...") is set for it alone.
inline CommandResult run_skein(const std::string& arguments, const std::string& environment = "") {
  TempDir capture;
  const auto out_file = capture / "stdout";
  const auto err_file = capture / "stderr";
  const std::string command = (environment.empty() ? "" : "env " + environment + " ") +
                              std::string(SKEIN_CLI_PATH) + " " + arguments + " >" +
                              out_file.string() + " 2>" + err_file.string();
  const int raw = std::system(command.c_str());
  CommandResult result;
  result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  result.out = read_text(out_file);
  result.err = read_text(err_file);
  return result;
}

inline std::string source_path(const std::string& relative) {
  return std::string(SKEIN_SOURCE_DIR) + "/" + relative;
}

// A shipped scenario (`relative` to the source tree) with `sets` applied, run with the
// built-in plugins and solvers on `threads` threads.
inline RunOutcome run_shipped(const std::string& relative, const std::vector<std::string>& sets = {},
                              int threads = 2) {
  const Scenario scenario = load_scenario(source_path(relative), sets);
  ScenarioRun run(scenario, plugins::builtin_plugins(), solvers::builtin_solvers(), threads);
  return run.run();
}

// The agents of a scenario, as its plugin builds them.
inline std::vector<AgentSetup> agents_of(const std::string& scenario_file, Horizon* horizon,
                                         const std::vector<std::string>& overrides = {}) {
  const Scenario scenario = load_scenario(source_path(scenario_file), overrides);
  const PluginContext context{scenario.horizon, scenario.duration_s, scenario.seed};
  auto instance = plugins::builtin_plugins().get(scenario.plugin).build(*scenario.problem, context);
  *horizon = scenario.horizon;
  return instance->agents();
}

// What agent `self` hears from the others: each one's state held under neutral
// controls over the horizon.
inline std::vector<NeighbourPrediction> neighbours_of(const std::vector<AgentSetup>& agents,
                                                      int self, const Horizon& horizon) {
  std::vector<NeighbourPrediction> out;
  for (int j = 0; j < static_cast<int>(agents.size()); ++j) {
    if (j == self) continue;
    const auto& dynamics = *agents[j].dynamics;
    const ControlSequence held(dynamics.neutral_control().replicate(1, horizon.steps));
    Prediction p = rollout(dynamics, agents[j].initial_state, held, horizon.dt_s, 0.0);
    NeighbourPrediction n;
    n.agent_id = j;
    n.states = p.states;
    n.positions_m.resize(3, p.states.cols());
    for (Eigen::Index q = 0; q < p.states.cols(); ++q) {
      n.positions_m.col(q) = dynamics.position_m(p.states.col(q));
    }
    out.push_back(std::move(n));
  }
  return out;
}

}  // namespace skein::testing
