// The validation run as a test: our kernels against the exact reference on
// 100,000 generated pairs per type (random and degenerate), and a small run
// with FCL and libccd to check the report is complete.
#include "clearance/validation/validation_runner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

namespace clearance::validation {
namespace {

// CI's sanitizer pass scales the pair count down (CLEARANCE_TEST_SCALE).
std::uint64_t scaled(std::uint64_t n) {
  const char* scale = std::getenv("CLEARANCE_TEST_SCALE");
  return scale ? std::max<std::uint64_t>(1000, static_cast<std::uint64_t>(n * std::atof(scale))) : n;
}

// Witnesses lie on their surfaces to a few 1e-13 of the scene scale; the
// largest, up to ~2.4e-12, are box–box near-touching contacts where a face
// axis wins an axis tie and the incident vertex is clamped (box_box.h).
constexpr double kWitnessRelativeTolerance = 4e-12;

class ValidationPerType : public ::testing::TestWithParam<PairType> {};

TEST_P(ValidationPerType, KernelsMatchTheReference) {
  ValidationOptions options;
  options.pairs_per_type = scaled(100000);
  options.seed = 2026;
  options.types = {GetParam()};
  options.run_fcl = false;
  options.run_ccd = false;
  options.run_bullet = false;
  const ValidationReport report = run_validation(options);
  ASSERT_EQ(report.entries.size(), 2u);
  std::uint64_t samples = 0;
  for (auto entry : report.entries) {
    samples += entry.samples;
    const EngineStats& ours = entry.engine("clearance");
    SCOPED_TRACE(std::string(pair_type_name(entry.type)) + (entry.penetrating ? " penetrating" : " separated"));
    EXPECT_LE(ours.max_abs_error, options.tolerance_m)
        << "worst index " << ours.worst_index << " family '" << ours.worst_family << "'";
    EXPECT_LE(ours.max_witness_error, options.tolerance_m);
    EXPECT_LE(ours.witness_max_error, kWitnessRelativeTolerance)
        << "worst index " << ours.witness_worst_index << " family '" << ours.witness_worst_family << "'";
    EXPECT_EQ(ours.overlap_disagreements, 0u);
    // Both states must be well represented for the test to mean anything.
    EXPECT_GT(entry.samples, options.pairs_per_type / 10);
  }
  EXPECT_EQ(samples, options.pairs_per_type);
  EXPECT_TRUE(report.clearance_within_tolerance());
}

INSTANTIATE_TEST_SUITE_P(AllPairTypes, ValidationPerType, ::testing::ValuesIn(kAllPairTypes), [](const auto& info) {
  std::string name = pair_type_name(info.param);
  name.erase(std::remove(name.begin(), name.end(), '-'), name.end());
  return name;
});

TEST(Validation, ReportCarriesEveryEngineAndKey) {
  ValidationOptions options;
  options.pairs_per_type = 300;
  options.engine_pairs_per_type = 300;
  options.types = {PairType::kSphereSphere, PairType::kCapsuleBox, PairType::kBoxHalfspace};
  options.fcl_timeout_s = 0.05;
  const ValidationReport report = run_validation(options);
  const nlohmann::json json = to_json(report);
  ASSERT_EQ(json["pairs"].size(), 6u);
  for (const auto& entry : json["pairs"]) {
    EXPECT_TRUE(entry.contains("type") && entry.contains("state") && entry.contains("samples"));
    for (const char* engine : {"clearance", "fcl_libccd", "fcl_indep", "ccd", "bullet", "bullet_gjk"}) {
      ASSERT_TRUE(entry.contains(engine)) << engine;
      for (const char* key : {"max_abs_error", "over_1e-4", "crashes", "stalls", "witness_max_error"}) {
        EXPECT_TRUE(entry[engine].contains(key)) << engine << "." << key;
      }
    }
  }
  // FCL's closed form for sphere-sphere separated pairs is exact.
  for (auto entry : report.entries) {
    if (entry.type == PairType::kSphereSphere && !entry.penetrating) {
      EXPECT_GT(entry.engine("fcl_indep").samples, 0u);
      EXPECT_LT(entry.engine("fcl_indep").max_abs_error, 1e-9);
      // Bullet's cores are the centres there: GJK on two points is exact.
      EXPECT_GT(entry.engine("bullet").samples, 0u);
      EXPECT_LT(entry.engine("bullet").max_abs_error, 1e-9);
    }
  }
  EXPECT_NE(to_markdown(report).find("capsule-box"), std::string::npos);
}

TEST(Validation, ReplayNamesTheCaseAndTheEngines) {
  const std::string text = replay_pair(PairType::kSphereCapsule, 1, 19);
  EXPECT_NE(text.find("sphere-capsule seed 1 index 19"), std::string::npos) << text;
  EXPECT_NE(text.find("reference"), std::string::npos);
  EXPECT_NE(text.find("fcl_libccd"), std::string::npos);
  EXPECT_NE(text.find("bullet_gjk"), std::string::npos);
}

}  // namespace
}  // namespace clearance::validation
