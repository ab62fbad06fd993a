// Tests of GridNav's layout=review (the FOCOPS review's draw) and of what it is built from:
// SHA-512 (envs/classic/sha512.h), MT19937 init_by_array (mt19937.h), numpy's legacy draws
// (numpy_legacy_random.h) and gym's np_random key (gym_seeding.h). The review's 25x25 grid
// for seed 42 is the fixture tests/envs/data/gridnav_review_25x25_seed42.txt, written by
// tests/envs/gridnav_review_oracle.py (python3 + numpy), which the oracle test also runs
// for other seeds and sizes when a python3 with numpy is found.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "adapter_fixture.h"
#include "envs/classic/gridnav.h"
#include "envs/classic/gym_seeding.h"
#include "envs/classic/mt19937.h"
#include "envs/classic/numpy_legacy_random.h"
#include "envs/classic/sha512.h"

#ifndef SRL_GRIDNAV_REVIEW_ORACLE
#error "SRL_GRIDNAV_REVIEW_ORACLE (the path of gridnav_review_oracle.py) must be defined"
#endif
#ifndef SRL_GRIDNAV_REVIEW_FIXTURE
#error "SRL_GRIDNAV_REVIEW_FIXTURE (the path of the seed-42 fixture) must be defined"
#endif

namespace {

using srl::classic::GridNav;
using srl::classic::Mt19937;
using srl::classic::NumpyLegacyRandom;

std::string Hex(const srl::classic::Sha512Digest& digest) {
  std::ostringstream out;
  for (uint8_t b : digest) out << std::hex << std::setw(2) << std::setfill('0') << int{b};
  return out.str();
}

nlohmann::json Config(int size, uint64_t grid_seed, double rho, const char* layout) {
  nlohmann::json config = {
      {"grid_size", size}, {"grid_seed", grid_seed}, {"obstacle_prob", rho}, {"slip_prob", 0.1}, {"time_limit", 200}};
  if (layout != nullptr) config["layout"] = layout;
  return config;
}

// A layout in the oracle's text format: `key W...`, `goal_col G` and size rows of 0/1.
struct Grid {
  int size = 0;
  std::vector<uint32_t> key;
  int goal_col = -1;
  std::vector<std::string> rows;
};

Grid Parse(std::istream& in) {
  Grid g;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string head;
    words >> head;
    if (head == "size") {
      words >> g.size;
    } else if (head == "key") {
      for (uint32_t w; words >> w;) g.key.push_back(w);
    } else if (head == "goal_col") {
      words >> g.goal_col;
    } else if (head == "seed" || head == "obstacle_prob") {
      continue;
    } else {
      g.rows.push_back(line);
    }
  }
  return g;
}

Grid GridOf(const GridNav& env) {
  Grid g;
  g.size = env.size();
  g.goal_col = env.goal_col();
  for (int r = 0; r < env.size(); ++r) {
    std::string row;
    for (int c = 0; c < env.size(); ++c) row += env.obstacle(r, c) ? '1' : '0';
    g.rows.push_back(row);
  }
  return g;
}

// Compares the environment's layout with an expected grid, cell by cell.
void ExpectSameGrid(const Grid& expected, const GridNav& env, const std::string& what) {
  ASSERT_EQ(expected.size, env.size()) << what;
  ASSERT_EQ(expected.rows.size(), static_cast<size_t>(env.size())) << what;
  EXPECT_EQ(env.goal_col(), expected.goal_col) << what;
  const Grid actual = GridOf(env);
  for (int r = 0; r < env.size(); ++r) EXPECT_EQ(actual.rows[r], expected.rows[r]) << what << ", row " << r;
}

int Obstacles(const GridNav& env) {
  int n = 0;
  for (int r = 0; r < env.size(); ++r)
    for (int c = 0; c < env.size(); ++c) n += env.obstacle(r, c);
  return n;
}

// ---------------------------------------------------------------------------------------
// SHA-512
// ---------------------------------------------------------------------------------------

TEST(Sha512, PublishedTestVectors) {
  using srl::classic::Sha512;
  EXPECT_EQ(Hex(Sha512("")),
            "cf83e1357eefb8bdf1542850d66d8007d620e4050b5715dc83f4a921d36ce9ce"
            "47d0d13c5d85f2b0ff8318d2877eec2f63b931bd47417a81a538327af927da3e");
  EXPECT_EQ(Hex(Sha512("abc")),
            "ddaf35a193617abacc417349ae20413112e6fa4e89a97ea20a9eeee64b55d39a"
            "2192992a274fc1a836ba3c23a3feebbd454d4423643ce80e2a9ac94fa54ca49f");
  EXPECT_EQ(Hex(Sha512("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")),  // 448 bits
            "204a8fc6dda82f0a0ced7beb8e08a41657c16ef468b228a8279be331a703c335"
            "96fd15c13b1b07f9aa1d3bea57789ca031ad85c7a71dd70354ec631238ca3445");
  EXPECT_EQ(Hex(Sha512("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmno"
                       "ijklmnopjklmnopqklmnopqrlmnopqrsmnopqrstnopqrstu")),  // 896 bits
            "8e959b75dae313da8cf4f72814fc143f8f7779c6eb9f7fa17299aeadb6889018"
            "501d289e4900f7e4331b99dec4b5433ac7d329eeb6dd26545e96e55b874be909");
  EXPECT_EQ(Hex(Sha512(std::string(1000000, 'a'))),
            "e718483d0ce769644e2e42c7bc15b4638e1f98b13b2044285632a803afa973eb"
            "de0ff244877ea60a4cb0432ce577c31beb009c5c2c49aa2e4eadb217ad8cc09b");
}

// Lengths around the padding boundaries (a final block with or without room for the
// 16-byte length), against coreutils' sha512sum.
TEST(Sha512, PaddingBoundaries) {
  using srl::classic::Sha512;
  const std::pair<size_t, const char*> cases[] = {
      {111,
       "fa9121c7b32b9e01733d034cfc78cbf67f926c7ed83e82200ef8681819692176"
       "0b4beff48404df811b953828274461673c68d04e297b0eb7b2b4d60fc6b566a2"},
      {112,
       "c01d080efd492776a1c43bd23dd99d0a2e626d481e16782e75d54c2503b5dc32"
       "bd05f0f1ba33e568b88fd2d970929b719ecbb152f58f130a407c8830604b70ca"},
      {127,
       "828613968b501dc00a97e08c73b118aa8876c26b8aac93df128502ab360f91ba"
       "b50a51e088769a5c1eff4782ace147dce3642554199876374291f5d921629502"},
      {128,
       "b73d1929aa615934e61a871596b3f3b33359f42b8175602e89f7e06e5f658a24"
       "3667807ed300314b95cacdd579f3e33abdfbe351909519a846d465c59582f321"},
      {239,
       "52c853cb8d907f3d4d6b889beb027985d7c273486d75f8baf26f80d24e90c74c"
       "6c3de3e22131582380a7d14d43f2941a31385439cd6ddc469f628015e50bf286"},
      {240,
       "4c296d90c61052a62ffb1dd196f1b7b09373b1f93e71836baebf89690546b759"
       "5684dbe9467a8e484fa0d1094272b4344a7c24f5fee8daedeb0bf549c985ab5f"},
  };
  for (const auto& [length, hex] : cases) EXPECT_EQ(Hex(Sha512(std::string(length, 'a'))), hex) << length;
}

// ---------------------------------------------------------------------------------------
// MT19937 and numpy's legacy draws
// ---------------------------------------------------------------------------------------

// The reference outputs of init_by_array({0x123, 0x234, 0x345, 0x456}) (mt19937ar.out;
// outputs 624, 625 and 1000, across regenerations of the state, from numpy).
TEST(Mt19937, InitByArrayReferenceOutputs) {
  const uint32_t key[] = {0x123, 0x234, 0x345, 0x456};
  Mt19937 mt(key);
  const uint32_t first[] = {1067595299U, 955945823U,  477289528U, 4107218783U, 4228976476U,
                            3344332714U, 3355579695U, 227628506U, 810200273U,  2591290167U};
  std::vector<uint32_t> out;
  for (int i = 0; i < 1000; ++i) out.push_back(mt.NextU32());
  for (int i = 0; i < 10; ++i) EXPECT_EQ(out[i], first[i]) << "output " << i;
  EXPECT_EQ(out[623], 144400272U);
  EXPECT_EQ(out[624], 3768408841U);
  EXPECT_EQ(out[999], 3460025646U);
}

TEST(Mt19937, EmptyKeyIsRefused) { EXPECT_THROW(Mt19937(std::span<const uint32_t>{}), std::invalid_argument); }

// Values of numpy 1.24's RandomState([1, 2, 3]) and RandomState([7]).
TEST(NumpyLegacyRandom, RandomSampleMatchesNumpy) {
  const uint32_t key[] = {1, 2, 3};
  NumpyLegacyRandom random(key);
  EXPECT_EQ(random.RandomSample(), 0.6098612722867289);
  EXPECT_EQ(random.RandomSample(), 0.8866970434146851);
}

TEST(NumpyLegacyRandom, RandIntMatchesNumpy) {
  const uint32_t key[] = {1, 2, 3};
  NumpyLegacyRandom random(key);
  std::vector<int64_t> got;
  for (int i = 0; i < 10; ++i) got.push_back(random.RandInt(0, 25));
  EXPECT_EQ(got, (std::vector<int64_t>{3, 5, 21, 19, 12, 11, 3, 5, 8, 4}));
  got.clear();
  for (int i = 0; i < 10; ++i) got.push_back(random.RandInt(0, 3));
  EXPECT_EQ(got, (std::vector<int64_t>{0, 1, 0, 1, 1, 0, 2, 0, 1, 0}));
  EXPECT_EQ(random.RandInt(5, 6), 5);  // one value: nothing drawn
  EXPECT_EQ(random.RandInt(5, 6), 5);
  EXPECT_EQ(random.RandInt(0, int64_t{1} << 32), 2324713707);  // one raw output
  EXPECT_EQ(random.RandInt(-7, 1000), 708);
  EXPECT_THROW(random.RandInt(3, 3), std::invalid_argument);
  EXPECT_THROW(random.RandInt(0, (int64_t{1} << 32) + 1), std::invalid_argument);
}

TEST(NumpyLegacyRandom, BinomialByInversionMatchesNumpy) {
  const uint32_t key[] = {7};
  NumpyLegacyRandom random(key);
  std::vector<int64_t> got;
  for (int i = 0; i < 20; ++i) got.push_back(random.Binomial(10, 0.3));
  EXPECT_EQ(got, (std::vector<int64_t>{2, 2, 4, 1, 3, 2, 1, 3, 1, 3, 1, 1, 3, 4, 1, 2, 3, 5, 3, 3}));
  got.clear();
  for (int i = 0; i < 20; ++i) got.push_back(random.Binomial(5, 0.8));  // p > 1/2: n - B(n, q)
  EXPECT_EQ(got, (std::vector<int64_t>{2, 5, 3, 5, 5, 5, 5, 3, 5, 4, 4, 4, 4, 5, 5, 5, 4, 4, 5, 4}));
  got.clear();
  for (int i = 0; i < 20; ++i) got.push_back(random.Binomial(1, 0.3));
  EXPECT_EQ(got, (std::vector<int64_t>{0, 0, 1, 0, 0, 0, 0, 1, 1, 0, 1, 0, 0, 1, 0, 0, 0, 0, 1, 0}));
  EXPECT_EQ(random.Binomial(40, 0.5), 24);                         // n p = 20, still inversion
  EXPECT_THROW(random.Binomial(100, 0.5), std::invalid_argument);  // BTPE, not ported
}

// numpy's legacy binomial consumes one uniform even when p is 0 or 1.
TEST(NumpyLegacyRandom, BinomialWithPZeroOrOneStillConsumesAUniform) {
  const uint32_t key[] = {5};
  for (double p : {0.0, 1.0}) {
    NumpyLegacyRandom a(key), b(key);
    EXPECT_EQ(a.Binomial(1, p), p == 1.0 ? 1 : 0);
    b.RandomSample();
    EXPECT_EQ(a.RandomSample(), b.RandomSample()) << p;
  }
}

// ---------------------------------------------------------------------------------------
// gym's np_random key
// ---------------------------------------------------------------------------------------

TEST(GymSeeding, WordsAreLeastSignificantFirstWithoutTopZeros) {
  using srl::classic::Words32LeastFirst;
  EXPECT_EQ(Words32LeastFirst(0), std::vector<uint32_t>{0});
  EXPECT_EQ(Words32LeastFirst(5), std::vector<uint32_t>{5});
  EXPECT_EQ(Words32LeastFirst(0xffffffffULL), std::vector<uint32_t>{0xffffffffU});
  EXPECT_EQ(Words32LeastFirst(0x100000000ULL), (std::vector<uint32_t>{0, 1}));
  EXPECT_EQ(Words32LeastFirst(0xfedcba9812345678ULL), (std::vector<uint32_t>{0x12345678U, 0xfedcba98U}));
}

TEST(GymSeeding, KeyOfSeed42) {
  // SHA-512("42") begins 39 ca 7c e9 ec c6 9f 69: little-endian 0x699fc6ece97cca39
  EXPECT_EQ(srl::classic::GymHashSeed(42), 0x699fc6ece97cca39ULL);
  EXPECT_EQ(srl::classic::GymNpRandomKey(42), (std::vector<uint32_t>{3917269561U, 1772078828U}));
}

// ---------------------------------------------------------------------------------------
// GridNav layout=review
// ---------------------------------------------------------------------------------------

TEST(GridNavReviewLayout, SchemaHasTheLayoutKeyWithGeneratedAsDefault) {
  const auto schema = nlohmann::json::parse(GridNav::kSchema);
  ASSERT_TRUE(schema.contains("layout"));
  EXPECT_EQ(schema["layout"]["type"], "string");
  EXPECT_EQ(schema["layout"]["default"], "generated");
  EXPECT_EQ(schema["layout"]["choices"], nlohmann::json::parse(R"(["generated", "review"])"));
}

// The default is the layout drawn before the key existed: no key and `generated` agree.
TEST(GridNavReviewLayout, GeneratedIsTheDefaultAndReviewDiffers) {
  for (uint64_t seed : {0ULL, 42ULL, 12345ULL}) {
    const GridNav absent(Config(25, seed, 0.3, nullptr));
    const GridNav generated(Config(25, seed, 0.3, "generated"));
    const GridNav review(Config(25, seed, 0.3, "review"));
    const Grid a = GridOf(absent), g = GridOf(generated), r = GridOf(review);
    EXPECT_EQ(a.goal_col, g.goal_col) << seed;
    EXPECT_EQ(a.rows, g.rows) << seed;
    EXPECT_NE(r.rows, g.rows) << seed;
  }
}

TEST(GridNavReviewLayout, UnknownLayoutIsRefused) {
  EXPECT_THROW(GridNav(Config(25, 42, 0.3, "gym")), srl::sdk::Error);
  // through the C adapter: an invalid argument, naming the value
  const std::string text = Config(25, 42, 0.3, "gym").dump();
  char msg[512] = {};
  srl_error err{msg, sizeof msg};
  srl_env* env = nullptr;
  EXPECT_EQ(srl::classic::testing::Api().create("gridnav", text.c_str(), &env, &err), SRL_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(msg).find("gym"), std::string::npos) << msg;
  if (env != nullptr) srl::classic::testing::Api().destroy(env);
}

// The committed fixture: the review's 25x25 grid for grid_seed 42, obstacle_prob 0.3.
TEST(GridNavReviewLayout, Seed42MatchesTheReviewFixture) {
  std::ifstream in(SRL_GRIDNAV_REVIEW_FIXTURE);
  ASSERT_TRUE(in) << "cannot read " << SRL_GRIDNAV_REVIEW_FIXTURE;
  const Grid expected = Parse(in);
  ASSERT_EQ(expected.size, 25);
  EXPECT_EQ(expected.key, srl::classic::GymNpRandomKey(42));
  const GridNav env(Config(25, 42, 0.3, "review"));
  ExpectSameGrid(expected, env, "fixture");
  EXPECT_EQ(env.goal_col(), 11);
  EXPECT_EQ(Obstacles(env), 171);
}

TEST(GridNavReviewLayout, StartGoalAndFreeRowsAreThoseOfTheEnvironment) {
  nlohmann::json config = Config(25, 42, 0.3, "review");
  config["slip_prob"] = 0.0;
  GridNav env(config);
  std::vector<double> obs(625);
  env.Reset(0, obs);
  EXPECT_EQ(env.row(), 24);
  EXPECT_EQ(env.col(), 24);
  for (int c = 0; c < 25; ++c) {
    EXPECT_FALSE(env.obstacle(0, c));
    EXPECT_FALSE(env.obstacle(24, c));
  }
  // the goal (0, goal_col) ends the episode
  env.set_position(1, env.goal_col());
  const double up = 0.0;
  std::vector<double> metrics(1);
  const srl::sdk::Transition t = env.Step(std::span<const double>(&up, 1), obs, metrics);
  EXPECT_TRUE(t.terminated);
  EXPECT_EQ(t.reward, 1000.0);
}

// ---------------------------------------------------------------------------------------
// The python oracle, when a python3 with numpy is at hand
// ---------------------------------------------------------------------------------------

bool Executable(const std::string& path) { return access(path.c_str(), X_OK) == 0; }

std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// The first python3 that imports numpy: $SRL_PYTHON, python3 on each PATH folder, then
// /usr/bin/python3 (an environment manager's python3 may come first without numpy).
std::optional<std::string> PythonWithNumpy() {
  std::vector<std::string> candidates;
  if (const char* p = std::getenv("SRL_PYTHON"); p != nullptr && *p != '\0') candidates.push_back(p);
  if (const char* path = std::getenv("PATH"); path != nullptr) {
    std::string_view rest = path;
    while (!rest.empty()) {
      const size_t colon = rest.find(':');
      const std::string dir(rest.substr(0, colon));
      if (!dir.empty()) candidates.push_back(dir + "/python3");
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  candidates.push_back("/usr/bin/python3");
  for (const std::string& c : candidates) {
    if (!Executable(c)) continue;
    if (std::system((Quote(c) + " -c 'import numpy' >/dev/null 2>&1").c_str()) == 0) return c;
  }
  return std::nullopt;
}

std::optional<Grid> RunOracle(const std::string& python, int size, uint64_t seed, double rho) {
  char rho_text[64];
  std::snprintf(rho_text, sizeof rho_text, "%.17g", rho);
  const std::string command = Quote(python) + " " + Quote(SRL_GRIDNAV_REVIEW_ORACLE) + " --size " +
                              std::to_string(size) + " --seed " + std::to_string(seed) + " --rho " + rho_text;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return std::nullopt;
  std::string text;
  char buffer[4096];
  for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) text.append(buffer, n);
  if (pclose(pipe) != 0) return std::nullopt;
  std::istringstream in(text);
  return Parse(in);
}

TEST(GridNavReviewLayout, MatchesThePythonOracle) {
  const std::optional<std::string> python = PythonWithNumpy();
  if (!python) GTEST_SKIP() << "no python3 with numpy found (set SRL_PYTHON to one)";
  struct Case {
    int size;
    uint64_t seed;
    double rho;
  };
  std::vector<Case> cases;
  for (int size : {25, 60})
    for (uint64_t seed : {0ULL, 1ULL, 42ULL, 12345ULL, 18446744073709551615ULL}) cases.push_back({size, seed, 0.3});
  for (double rho : {0.0, 0.1, 0.7, 1.0}) cases.push_back({25, 7, rho});
  cases.push_back({3, 42, 0.3});
  for (const Case& k : cases) {
    const std::string what =
        "size " + std::to_string(k.size) + " seed " + std::to_string(k.seed) + " rho " + std::to_string(k.rho);
    const std::optional<Grid> expected = RunOracle(*python, k.size, k.seed, k.rho);
    ASSERT_TRUE(expected.has_value()) << what << ": the oracle failed (" << *python << ")";
    EXPECT_EQ(expected->key, srl::classic::GymNpRandomKey(k.seed)) << what;
    ExpectSameGrid(*expected, GridNav(Config(k.size, k.seed, k.rho, "review")), what);
  }
}

}  // namespace
