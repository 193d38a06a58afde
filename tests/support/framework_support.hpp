#pragma once
// Helpers shared by every test suite that need the framework library alone: test
// functions, loop settings, temporary directories, CSV reading, comparing runs, and
// running the `skein` binary.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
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
#include "skein/framework/optimization/test_functions.hpp"
#include "skein/framework/loop/run_record.hpp"
#include "skein/framework/optimization/solver.hpp"
#include "same_run.hpp"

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
                         Eigen::VectorXd::Constant(dim, 10.0), RosenbrockFunction{});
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
// gradient backends (Rosenbrock: test_functions.hpp, which the benchmarks share).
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

// The scenario most command-line tests run: the paper's second simulation.
inline const std::string kPaperSim2 = source_path("scenarios/paper-sim2.yaml");

// Radians in a degree, for angles the tests write in degrees.
inline constexpr double kDeg = std::numbers::pi / 180.0;

// Two solves that must be one and the same run: answer, cost, log, counts and final
// population, bit for bit.
inline void expect_same_solve(const SolveResult& a, const SolveResult& b) {
  EXPECT_EQ(a.best, b.best);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.best_cost_log, b.best_cost_log);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.iterations_to_best, b.iterations_to_best);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.final_population, b.final_population);
}

}  // namespace skein::testing
