// Golden answers: every evolutionary backend, at a fixed seed, gives bit for bit the
// answer, final population and best-cost log it gave when these values were recorded
// (commit 13fd249). Speed work on the backends must consume the same random stream in
// the same order and do the same arithmetic, so that every published figure and
// trajectory stays valid; a change that alters a value here changes results, and must
// say so. The cases cover each bounds policy on a problem whose optimum lies near the
// box (so trials are repaired), the warm start of pre-dmpc-de, and the feasibility rule
// on a constrained problem.
//
// The values are hexadecimal floating point, so they are exact; the populations and
// logs are pinned by a 64-bit FNV-1a hash of their bytes.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "framework_support.hpp"
#include "lane_support.hpp"
#include "skein/framework/optimization/function_problem.hpp"
#include "skein/solvers/builtin_solvers.hpp"

namespace skein::solvers {
namespace {

struct GoldenCase {
  std::string name;
  std::string solver;
  OptionMap options;
  std::shared_ptr<const LocalProblem> problem;
  WarmStart warm;
  std::uint64_t seed;
};

struct Golden {
  double cost;
  long long evaluations;
  int iterations;
  int iterations_to_best;
  std::vector<double> best;
  std::uint64_t population_hash;
  std::uint64_t log_hash;
};

std::uint64_t fnv1a(const double* data, Eigen::Index count) {
  std::uint64_t hash = 1469598103934665603ULL;
  for (Eigen::Index i = 0; i < count; ++i) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, data + i, sizeof bits);
    for (int byte = 0; byte < 8; ++byte) {
      hash ^= (bits >> (8 * byte)) & 0xffU;
      hash *= 1099511628211ULL;
    }
  }
  return hash;
}

std::vector<GoldenCase> golden_cases() {
  const OptionMap budget = {
      {"population", "30"}, {"max_generations", "300"}, {"stall_generations", "0"}};
  auto sphere = std::make_shared<FunctionProblem>(testing::sphere(15));
  auto near_bound = std::make_shared<FunctionProblem>(
      "near-bound-15", Eigen::VectorXd::Constant(15, -5.0), Eigen::VectorXd::Constant(15, 5.0),
      [](const Eigen::Ref<const Eigen::VectorXd>& x) { return (x.array() - 4.8).square().sum(); });
  auto cubics = std::make_shared<decltype(testing::two_cubics())>(testing::two_cubics());
  WarmStart warm;  // pre-dmpc-de seeds one individual with it; the others ignore it
  warm.previous_best = Eigen::VectorXd::Constant(15, 1.0);
  std::vector<GoldenCase> cases;
  for (const std::string solver : {"de", "pre-dmpc-de", "shade", "pso", "ga", "glpso"}) {
    cases.push_back({solver + " sphere-15", solver, budget, sphere, warm, 42});
  }
  for (const std::string bounds : {"clip", "reflect", "midpoint", "resample"}) {
    for (const std::string solver : {"de", "shade", "pso", "glpso"}) {
      OptionMap options = budget;
      options["bounds"] = bounds;
      cases.push_back({solver + " near-bound-15 " + bounds, solver, options, near_bound, warm, 7});
    }
  }
  for (const std::string solver : {"de", "pre-dmpc-de", "shade", "pso", "ga", "glpso"}) {
    cases.push_back({solver + " two-cubics", solver, {}, cubics, {}, 3});  // default options
  }
  return cases;
}

// One row per case of golden_cases(), in order: cost, evaluations, iterations,
// iterations to best, answer, population hash, log hash.
const std::vector<Golden> kGolden = {
    {0x1.a6230966208e2p-19,
     9030,
     300,
     297,
     {0x1.1ac7729e99327p-11, 0x1.50192087c859p-11, 0x1.b55944c52320bp-12, -0x1.069a388686dd7p-11,
      0x1.17a1086517298p-12, 0x1.e22e8dc721ce2p-13, 0x1.d6ebec3c47191p-12, 0x1.02ac00b634968p-11,
      -0x1.0350bd4bcda18p-14, -0x1.6972a645fa20fp-11, 0x1.25d203fc2cafp-17, 0x1.83080d09fd9ap-11,
      -0x1.6ce051d3ea2fp-16, -0x1.806429ec9e452p-12, 0x1.1a868fbf3aaa1p-11},
     0x9cdb2a3319a402d6ULL,
     0xfbdaee793cb0d65bULL},  // de sphere-15
    {0x1.b89d5f308b855p-18,
     9030,
     300,
     297,
     {-0x1.a2cd8810efaeap-10, 0x1.c33eb523bacfcp-13, -0x1.579aa51304601p-11, -0x1.989e6e88445cp-15,
      -0x1.38a5536cbfdacp-11, -0x1.7111e8e9938p-13, -0x1.bc01935d70808p-13, -0x1.19e492e72303ap-10,
      0x1.9130c6c7ff51ap-13, -0x1.1fdcfd32767dap-10, -0x1.8a0de114541d8p-12, 0x1.98632a1e06b88p-12,
      -0x1.7042e4a319968p-14, 0x1.3951658979e61p-12, -0x1.264725db8ac9p-11},
     0xf37504951fe9d197ULL,
     0x969d9388c0506bfaULL},  // pre-dmpc-de sphere-15
    {0x1.77f93d25f8dd2p-48,
     9030,
     300,
     300,
     {0x1.72890b4b395ap-31, 0x1.5c52c1f4b6b52p-28, -0x1.cf72d5869228dp-27, 0x1.d783b4ec809e7p-26,
      0x1.8fd471bbc337bp-27, 0x1.1319ada19d042p-26, -0x1.60ff5cadb323cp-25, 0x1.2698cb468142cp-28,
      -0x1.1b386e7927b6ap-25, -0x1.09efce62762d4p-26, 0x1.57404bd2a24acp-26, 0x1.ab2a6fcc68a6p-28,
      0x1.5d81122cb2b1p-27, 0x1.025ae3e9b8c88p-30, 0x1.23cca5d5c476p-26},
     0xbd837b37a8339278ULL,
     0x20785fd011379f3cULL},  // shade sphere-15
    {0x1.28a78f9c50ff5p-34,
     9030,
     300,
     300,
     {-0x1.3036b630a6c8dp-18, -0x1.f349ac12357cp-23, 0x1.07b68c0b24778p-21, -0x1.f2ae6bda0308p-24,
      -0x1.1cd045f46b11cp-18, 0x1.5d088f8851496p-19, -0x1.96d3adee687bbp-22, -0x1.ee5833c1ff261p-19,
      0x1.00023a439a26fp-22, 0x1.2adadbcd4ddp-21, -0x1.51b0b707b211bp-20, 0x1.2792c9e7a6a9ap-21,
      0x1.19c583689ba02p-25, -0x1.fcd8489d41004p-20, 0x1.93cb7dccbe1ap-20},
     0x24f0ff4f0a9c2dddULL,
     0x6e53e6ea02e61b8aULL},  // pso sphere-15
    {0x1.c617fbd76faa5p-5,
     8730,
     300,
     267,
     {0x1.03eb97fead1e8p-7, -0x1.3923ed4ab085cp-11, -0x1.4f2e03ec43656p-6, -0x1.b51bea4be88dep-5,
      -0x1.223dd61f5bdp-5, -0x1.d069f8e78ea3p-12, 0x1.dc737c2c711fep-5, -0x1.42ace44bac898p-5,
      -0x1.82e5cb1b20d8p-4, -0x1.420752ba907p-10, 0x1.19abcfb7beb22p-4, 0x1.8fab51b1f12bap-5,
      0x1.423d9246cbc8p-11, 0x1.3510fe8e9438ep-3, -0x1.5943db800299ap-4},
     0x9b31365b40921c82ULL,
     0xb0feaf8fbf6f7eddULL},  // ga sphere-15
    {0x1.001d74bbb0734p-41,
     18030,
     300,
     297,
     {-0x1.3cfde834607dap-25, 0x1.481fe96a8ae7cp-23, -0x1.05934045574b2p-22, 0x1.f59fdf9914259p-23,
      0x1.873210b082e8ap-23, 0x1.8d7a44b177a4p-24, -0x1.1ca785e5ce4a1p-22, -0x1.d59d4b429123cp-24,
      -0x1.9811b700e6e8fp-24, -0x1.23f79bf9fd378p-24, -0x1.62208248a62c8p-24, 0x1.0cd7d4716b3f4p-22,
      0x1.ad8d968d0e375p-23, 0x1.be56088dc131cp-24, -0x1.037d2b0e4b946p-22},
     0xd48cd3edac75cb23ULL,
     0x29a2482bdd70e2bbULL},  // glpso sphere-15
    {0x1.26524303b0464p-22,
     9030,
     300,
     296,
     {0x1.3332c57a02e13p+2, 0x1.3331bf2542928p+2, 0x1.33350611373aep+2, 0x1.3335968d04c4fp+2,
      0x1.3335512dbe53fp+2, 0x1.3333cb93c5fd5p+2, 0x1.3330ba577e2aap+2, 0x1.3330dbd42e4d2p+2,
      0x1.3332d64df7e11p+2, 0x1.332ef5171062ep+2, 0x1.332edcb65414dp+2, 0x1.33309b0582058p+2,
      0x1.33347c95b50ep+2, 0x1.3332879ab1889p+2, 0x1.3333679d09b34p+2},
     0x5dc0cf47f5450f14ULL,
     0x5bfe774154f22b01ULL},  // de near-bound-15 clip
    {0x1.af64fb82c97b6p-45,
     9030,
     300,
     300,
     {0x1.33333377c4faap+2, 0x1.333332ccf292ep+2, 0x1.333333265a89bp+2, 0x1.333333849c983p+2,
      0x1.33333314e96dbp+2, 0x1.3333332b2ea3dp+2, 0x1.333333750288dp+2, 0x1.3333338f55a21p+2,
      0x1.333332fd3c6d3p+2, 0x1.3333331c256fcp+2, 0x1.3333331c9f48fp+2, 0x1.3333330cbfdc4p+2,
      0x1.3333335bf1c31p+2, 0x1.3333333231abdp+2, 0x1.333333a2703efp+2},
     0xe9634f475c460bf3ULL,
     0x9bf848041de2dc0aULL},  // shade near-bound-15 clip
    {0x1.1eb851eb851f5p-2,
     9030,
     300,
     262,
     {0x1.333333327b2afp+2, 0x1.3333333432abfp+2, 0x1.4p+2, 0x1.4p+2, 0x1.4p+2,
      0x1.3333333386e7ep+2, 0x1.4p+2, 0x1.33333334cdef7p+2, 0x1.333333344e6e3p+2, 0x1.4p+2,
      0x1.33333339eb846p+2, 0x1.3333332e5bee6p+2, 0x1.33333335f732ep+2, 0x1.4p+2, 0x1.4p+2},
     0xf1ece29ab0da2f0aULL,
     0xc3631c29bf2eb79bULL},  // pso near-bound-15 clip
    {0x1.426fab038876cp-44,
     18030,
     300,
     298,
     {0x1.333332ff8b246p+2, 0x1.33333380ef89cp+2, 0x1.3333337eacfdap+2, 0x1.333332906a6b3p+2,
      0x1.3333331bac2f6p+2, 0x1.3333331d505ep+2, 0x1.33333348789fcp+2, 0x1.333333127b6abp+2,
      0x1.333333b60f906p+2, 0x1.33333307cfc88p+2, 0x1.33333305b666p+2, 0x1.3333337638dp+2,
      0x1.3333338c32cf9p+2, 0x1.3333336d4c046p+2, 0x1.333333041c00fp+2},
     0xbf04d5d9808a2e50ULL,
     0x0787cd5d394965f3ULL},  // glpso near-bound-15 clip
    {0x1.056fb4003d594p-19,
     9030,
     300,
     299,
     {0x1.3334bc05bd00dp+2, 0x1.33333c753ccdep+2, 0x1.332fdd331e706p+2, 0x1.333414ad21c42p+2,
      0x1.3332a717bdc45p+2, 0x1.3329b05fff69fp+2, 0x1.33313a5ba4e74p+2, 0x1.332a30d04140dp+2,
      0x1.332caaeead89bp+2, 0x1.332d1178a8a8p+2, 0x1.3335669a94e46p+2, 0x1.3336f80c09a06p+2,
      0x1.3336231914f92p+2, 0x1.332824cbc1919p+2, 0x1.333d546869301p+2},
     0x3a82778687ac038dULL,
     0xe6d7cf2a1be54313ULL},  // de near-bound-15 reflect
    {0x1.22b86e33daf76p-45,
     9030,
     300,
     300,
     {0x1.333333064b623p+2, 0x1.33333394ddd12p+2, 0x1.333332f30fc1fp+2, 0x1.3333337ffb225p+2,
      0x1.3333338137afcp+2, 0x1.3333334b1a398p+2, 0x1.333333422b4a8p+2, 0x1.33333300d33e1p+2,
      0x1.33333317b5c0ep+2, 0x1.3333333bfafb8p+2, 0x1.333333248ae23p+2, 0x1.33333370ffab4p+2,
      0x1.33333345b5f23p+2, 0x1.3333332fd4e2cp+2, 0x1.3333331375b9cp+2},
     0xe62e7389d072a50aULL,
     0x1667cbc741ccffd2ULL},  // shade near-bound-15 reflect
    {0x1.fb410612e7674p-13,
     9030,
     300,
     300,
     {0x1.3306d18afb4c5p+2, 0x1.339bfa6390813p+2, 0x1.33627e4d5637ep+2, 0x1.3335289efb52ep+2,
      0x1.3293c653a76b3p+2, 0x1.330099c075345p+2, 0x1.3319f17994ec9p+2, 0x1.333d8622dbfc7p+2,
      0x1.32ff5ccc2fe0bp+2, 0x1.33226461793afp+2, 0x1.32c7240a2177fp+2, 0x1.32fb8e22323e7p+2,
      0x1.335989ea89c64p+2, 0x1.3359d0d5b17abp+2, 0x1.3344f191ab33ap+2},
     0x45459fdedf290007ULL,
     0x18a56bb1b1e8cef8ULL},  // pso near-bound-15 reflect
    {0x1.2b5907f97726ap-46,
     18030,
     300,
     300,
     {0x1.3333335526537p+2, 0x1.3333337844d07p+2, 0x1.3333335e26f2dp+2, 0x1.3333332743dc5p+2,
      0x1.3333331eadba1p+2, 0x1.3333335ac8fc6p+2, 0x1.33333348b8b0ep+2, 0x1.333332fd3c88cp+2,
      0x1.333332f2a9d4ep+2, 0x1.33333335176cp+2, 0x1.3333331b0a07fp+2, 0x1.3333334f97ec4p+2,
      0x1.3333333023fb9p+2, 0x1.3333332472f4fp+2, 0x1.3333333d2741bp+2},
     0x590e05d813f769acULL,
     0x98fef5348407b485ULL},  // glpso near-bound-15 reflect
    {0x1.1e51b5695f3f6p-21,
     9030,
     300,
     300,
     {0x1.3334127548e14p+2, 0x1.3330e6648494cp+2, 0x1.3337a0704bb11p+2, 0x1.3331fc81d1fb3p+2,
      0x1.3335ee763e251p+2, 0x1.33370fa72e20dp+2, 0x1.3332572e3e6c7p+2, 0x1.333844d128e39p+2,
      0x1.332e8821b010cp+2, 0x1.333057c01565bp+2, 0x1.3330c3c499095p+2, 0x1.333209f1b3646p+2,
      0x1.3331aab58ca25p+2, 0x1.3338539da012ep+2, 0x1.3332076d662e3p+2},
     0x7ccf4f309c10f68fULL,
     0x6259eba87e9e2cb3ULL},  // de near-bound-15 midpoint
    {0x1.77ad89f499c8ep-42,
     9030,
     300,
     300,
     {0x1.333332d670fd3p+2, 0x1.333332f167b19p+2, 0x1.33333453dac28p+2, 0x1.33333353147d8p+2,
      0x1.3333332adfefp+2, 0x1.333334bf99d06p+2, 0x1.3333338ca19f2p+2, 0x1.333332ea69501p+2,
      0x1.333332d8c52e1p+2, 0x1.33333319c6c83p+2, 0x1.3333322067a7p+2, 0x1.333333143a994p+2,
      0x1.3333332f6d6dbp+2, 0x1.3333331db9251p+2, 0x1.333333e3b3e73p+2},
     0x256a353382e90225ULL,
     0xbaf70ab7b1813529ULL},  // shade near-bound-15 midpoint
    {0x1.47ae4be21824bp-4,
     9030,
     300,
     293,
     {0x1.3335102390b2bp+2, 0x1.3331235e1758ep+2, 0x1.333295fc21593p+2, 0x1.33346e2274359p+2,
      0x1.332f0f84d69p+2, 0x1.3331f474d30ccp+2, 0x1.3332fcb097052p+2, 0x1.333272efa9beep+2,
      0x1.3ffffffffffffp+2, 0x1.3335249a05ca1p+2, 0x1.33335bf586097p+2, 0x1.3337cd0e981ap+2,
      0x1.33346ea95f44dp+2, 0x1.3fffffffffdf8p+2, 0x1.33331c084e466p+2},
     0x0a3586c02e18f41fULL,
     0x04035d90ce37438fULL},  // pso near-bound-15 midpoint
    {0x1.11cec7ca55eep-45,
     18030,
     300,
     300,
     {0x1.3333331001d56p+2, 0x1.33333372f6bfbp+2, 0x1.3333337eb915dp+2, 0x1.33333369dbf5dp+2,
      0x1.33333315ad337p+2, 0x1.3333336cbb12dp+2, 0x1.333332f6db057p+2, 0x1.333333298a0c9p+2,
      0x1.33333345402f5p+2, 0x1.3333336653ef2p+2, 0x1.3333336b8acd3p+2, 0x1.333332f54afc7p+2,
      0x1.33333360ab67cp+2, 0x1.3333334e4b265p+2, 0x1.33333346e007dp+2},
     0x9ab75216eb740052ULL,
     0x8658bfeae302faf7ULL},  // glpso near-bound-15 midpoint
    {0x1.3967adfc0d824p-13,
     9030,
     300,
     300,
     {0x1.33239e2903b46p+2, 0x1.334ec23f2f37ap+2, 0x1.33748cc9e379bp+2, 0x1.33afc0ff49daap+2,
      0x1.330ef6ed72f2ap+2, 0x1.3340bdc485e8cp+2, 0x1.3368f7ca3936ep+2, 0x1.3325527cb800ap+2,
      0x1.333c6bf6ba5f5p+2, 0x1.332925b6f2ba1p+2, 0x1.32de610ef4612p+2, 0x1.3355683721f5ep+2,
      0x1.3361066c56d23p+2, 0x1.32f347c6ac646p+2, 0x1.332f9db542233p+2},
     0xc305ca1fcae6ad49ULL,
     0xd7c9621c0835076fULL},  // de near-bound-15 resample
    {0x1.287f06c0fefc2p-42,
     9030,
     300,
     299,
     {0x1.333332cfc2efp+2, 0x1.333333eb320a2p+2, 0x1.33333254fd63ap+2, 0x1.333333be02486p+2,
      0x1.333332e4380c5p+2, 0x1.3333334f71c02p+2, 0x1.3333331773b68p+2, 0x1.333333165e98bp+2,
      0x1.3333326cdd0b8p+2, 0x1.3333328ed4f6dp+2, 0x1.33333400b5e35p+2, 0x1.33333380777bcp+2,
      0x1.333332adc7a13p+2, 0x1.333333f9dcc32p+2, 0x1.3333339aef4ffp+2},
     0xa170c841deb61583ULL,
     0x65a7e9d62a7511c6ULL},  // shade near-bound-15 resample
    {0x1.d983ae8f463bep+2,
     9030,
     300,
     264,
     {0x1.0c4086bca7d34p+2, 0x1.d37926b45f6a6p+1, 0x1.141a3148d11cp+2, 0x1.29866ac184ae9p+2,
      0x1.2d0cc4be4f166p+2, 0x1.d43060f06949p+1, 0x1.09067615a51d1p+2, 0x1.196c0322d108ap+2,
      0x1.f576a35911ff6p+1, 0x1.2fd101bf2370bp+2, 0x1.30c70189438bp+2, 0x1.e8a8bbd644905p+1,
      0x1.f63dba8ea452dp+1, 0x1.00ced15c34cd3p+2, 0x1.0a6e93b150e61p+2},
     0x68918e1eb3da0882ULL,
     0x598a8331c8ca189fULL},  // pso near-bound-15 resample
    {0x1.4573d3c090b58p-1,
     18030,
     300,
     300,
     {0x1.2f0dae3964c9cp+2, 0x1.2eb37c8d9f777p+2, 0x1.39fe33a0118fep+2, 0x1.25482626bdf3cp+2,
      0x1.2c0f04e767f82p+2, 0x1.2ceece7c3e84ep+2, 0x1.36267adb77d58p+2, 0x1.1d02d615204dap+2,
      0x1.0f35b00988b36p+2, 0x1.2c6cb632db6b3p+2, 0x1.217e226815246p+2, 0x1.2c0facc3bbff4p+2,
      0x1.309b5977439c4p+2, 0x1.34c68ed7852c1p+2, 0x1.2eb83477ac59ap+2},
     0x61525bf9deea9431ULL,
     0xab54a6095dfe3430ULL},  // glpso near-bound-15 resample
    {0x1.16b27b02c1a84p-1,
     4530,
     150,
     146,
     {0x1.555544cd3f8c3p-2, 0x1.2f681f99478a6p-2},
     0xcb6f9054b35a52b9ULL,
     0xf103080884675ca3ULL},  // de two-cubics
    {0x1.16b27b02c1a84p-1,
     4530,
     150,
     146,
     {0x1.555544cd3f8c3p-2, 0x1.2f681f99478a6p-2},
     0xcb6f9054b35a52b9ULL,
     0xf103080884675ca3ULL},  // pre-dmpc-de two-cubics
    {0x1.16b27b2c999fbp-1,
     4140,
     137,
     135,
     {0x1.555545778ac1fp-2, 0x1.2f681ff462f06p-2},
     0x1fbeb346a5a23631ULL,
     0xbd7a975f0ec2a41dULL},  // shade two-cubics
    {0x1.16b27b444399fp-1,
     4200,
     139,
     110,
     {0x1.5555444fed34ep-2, 0x1.2f682027e91bp-2},
     0xb8041971e8e5029aULL,
     0xc13fe2c6805a6f45ULL},  // pso two-cubics
    {0x1.5c034d8170308p-1,
     900,
     30,
     0,
     {0x1.5516f9357911cp-2, 0x1.d918fac2d183bp-2},
     0x865ecf509918cb4cULL,
     0x90e908b117b950edULL},  // ga two-cubics
    {0x1.16b27aed2b0e2p-1,
     8670,
     144,
     144,
     {0x1.55554478a7c16p-2, 0x1.2f681f6a46598p-2},
     0x77a3b3618f1a648dULL,
     0x34735a773468696aULL},  // glpso two-cubics
};

// On every dispatch target (AVX-512, AVX2, the portable baseline): the engine's refill and
// DE's trials run in SIMD lanes where the target has them, with the same bits.
TEST(Golden, EveryEvolutionaryBackendGivesItsRecordedAnswerBitForBit) {
  const std::vector<GoldenCase> cases = golden_cases();
  ASSERT_EQ(cases.size(), kGolden.size());
  skein::testing::on_every_target([&](const std::string&) {
    for (std::size_t k = 0; k < cases.size(); ++k) {
      const GoldenCase& c = cases[k];
      const Golden& expected = kGolden[k];
      const auto solver = builtin_solvers().make(c.solver, c.options);
      const SolveResult result = solver->solve(*c.problem, c.warm, c.seed);
      SCOPED_TRACE(c.name);
      EXPECT_EQ(result.cost, expected.cost);
      EXPECT_EQ(result.evaluations, expected.evaluations);
      EXPECT_EQ(result.iterations, expected.iterations);
      EXPECT_EQ(result.iterations_to_best, expected.iterations_to_best);
      EXPECT_EQ(std::vector<double>(result.best.begin(), result.best.end()), expected.best);
      EXPECT_EQ(fnv1a(result.final_population.data(), result.final_population.size()),
                expected.population_hash);
      EXPECT_EQ(fnv1a(result.best_cost_log.data(),
                      static_cast<Eigen::Index>(result.best_cost_log.size())),
                expected.log_hash);
    }
  });
}

}  // namespace
}  // namespace skein::solvers
