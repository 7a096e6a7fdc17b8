// SRDF collision pairs: the Panda's own SRDF (pairs checked by hand against
// the file), the pairs left for self-collision counted by hand, and broken
// SRDFs whose errors must name the file, the element and the culprit.
#include "clearance/robot/srdf.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "clearance/robot/urdf_loader.h"
#include "support/expect_throw_naming.h"
#include "support/temp_files.h"

namespace clearance {
namespace {

namespace fs = std::filesystem;
const std::string kRobots = std::string(CLEARANCE_PUBLISHED_ROBOTS);
const std::string kPandaDir = kRobots + "/example-robot-data/robots/panda_description";
const std::string kPanda = kPandaDir + "/urdf/panda.urdf";
const std::string kPandaCollision = kPandaDir + "/urdf/panda_collision.urdf";
const std::string kPandaSrdf = kPandaDir + "/srdf/panda.srdf";

using testing::TempDir;
constexpr auto expect_error_naming = testing::expect_throw_naming<SrdfError>;

using NamePair = std::pair<std::string, std::string>;

NamePair names(const RobotModel& model, const std::pair<int, int>& p) {
  std::string a = model.links()[static_cast<std::size_t>(p.first)].name;
  std::string b = model.links()[static_cast<std::size_t>(p.second)].name;
  if (b < a) std::swap(a, b);
  return {a, b};
}

TEST(Srdf, ReadsPandaPairs) {
  const std::vector<DisabledCollision> pairs = read_srdf_disabled_collisions(kPandaSrdf);
  ASSERT_EQ(pairs.size(), 35u);  // 35 <disable_collisions> lines in the file
  // First, a middle and the last element, as written.
  EXPECT_EQ(pairs.front().link1, "panda_hand");
  EXPECT_EQ(pairs.front().link2, "panda_leftfinger");
  EXPECT_EQ(pairs.front().reason, "Adjacent");
  EXPECT_EQ(pairs.front().line, 35);  // grep -n of the file
  EXPECT_EQ(pairs.front().file, kPandaSrdf);
  EXPECT_EQ(pairs[3].link1, "panda_hand");
  EXPECT_EQ(pairs[3].link2, "panda_link5");
  EXPECT_EQ(pairs[3].reason, "Default");
  EXPECT_EQ(pairs.back().link1, "panda_link7");
  EXPECT_EQ(pairs.back().link2, "panda_rightfinger");
  EXPECT_EQ(pairs.back().reason, "Never");
  EXPECT_EQ(pairs.back().line, 69);
}

// panda.urdf: 11 links carry geometry (link0..link7, hand, both fingers;
// link8 and hand_tcp have none), so 55 pairs. link7, link8 and hand are
// welded by fixed joints: one rigid body. Adjacent among the 11: link0-1 ..
// link5-6 (6), link6 with link7 and hand (2), link7-hand (same body), and
// each finger with link7 and hand (4) = 13, leaving 42. The fingers are two
// prismatic joints apart: checked.
TEST(Srdf, PandaCheckedPairsWithoutSrdf) {
  const RobotModel model = load_urdf(kPanda, UrdfOptions{{kRobots}});
  const auto pairs = self_collision_pairs(model);
  EXPECT_EQ(pairs.size(), 42u);
  std::set<NamePair> checked;
  for (const auto& p : pairs) checked.insert(names(model, p));
  EXPECT_FALSE(checked.count({"panda_hand", "panda_link7"}));
  EXPECT_FALSE(checked.count({"panda_hand", "panda_link6"}));
  EXPECT_FALSE(checked.count({"panda_leftfinger", "panda_link7"}));
  EXPECT_TRUE(checked.count({"panda_leftfinger", "panda_rightfinger"}));
  EXPECT_TRUE(checked.count({"panda_hand", "panda_link5"}));
  EXPECT_TRUE(checked.count({"panda_link0", "panda_link2"}));
  EXPECT_FALSE(checked.count({"panda_link0", "panda_link1"}));
  EXPECT_FALSE(checked.count({"panda_link7", "panda_link8"}));  // link8 has no geometry
  EXPECT_TRUE(std::is_sorted(pairs.begin(), pairs.end()));
  for (const auto& [a, b] : pairs) EXPECT_LT(a, b);
}

// With the SRDF every one of its 35 pairs lies among the 11 geometry links
// and covers the 9 adjacent ones, so 55 - 35 = 20 remain. Worked through the
// file link by link: link3, link4, link6, link7 and the hand are disabled
// against everything but link0..link2; what remains is
// {link0, link1, link2} x {link5, link6, link7, hand, leftfinger,
// rightfinger} and link5 with each finger.
TEST(Srdf, PandaCheckedPairsWithSrdf) {
  for (const std::string& urdf : {kPanda, kPandaCollision}) {
    SCOPED_TRACE(urdf);
    const RobotModel model = apply_srdf(load_urdf(urdf, UrdfOptions{{kRobots}}), kPandaSrdf);
    std::set<NamePair> expected;
    for (const char* low : {"panda_link0", "panda_link1", "panda_link2"}) {
      for (const char* high :
           {"panda_link5", "panda_link6", "panda_link7", "panda_hand", "panda_leftfinger", "panda_rightfinger"}) {
        NamePair p{low, high};
        if (p.second < p.first) std::swap(p.first, p.second);
        expected.insert(p);
      }
    }
    expected.insert({"panda_leftfinger", "panda_link5"});
    expected.insert({"panda_link5", "panda_rightfinger"});
    ASSERT_EQ(expected.size(), 20u);
    std::set<NamePair> checked;
    for (const auto& p : self_collision_pairs(model)) checked.insert(names(model, p));
    EXPECT_EQ(checked, expected);
    // Hand-checked entries of the file: Never, Default and Adjacent pairs.
    EXPECT_TRUE(model.is_disabled(model.link_index("panda_link0"), model.link_index("panda_link4")));
    EXPECT_TRUE(model.is_disabled(model.link_index("panda_link5"), model.link_index("panda_hand")));
    EXPECT_TRUE(model.is_disabled(model.link_index("panda_link7"), model.link_index("panda_hand")));
    EXPECT_FALSE(model.is_disabled(model.link_index("panda_link0"), model.link_index("panda_link5")));
    // The rest of the model is untouched.
    EXPECT_EQ(model.name(), "panda");
    EXPECT_EQ(model.num_positions(), 9);
  }
}

TEST(Srdf, EmptyRobotKeepsAdjacentPairs) {
  TempDir dir;
  const std::string path = dir.write("empty.srdf", "<?xml version=\"1.0\"?><robot name=\"panda\"/>");
  EXPECT_TRUE(read_srdf_disabled_collisions(path).empty());
  const RobotModel model = load_urdf(kPanda, UrdfOptions{{kRobots}});
  const RobotModel same = apply_srdf(model, path);
  EXPECT_EQ(same.disabled_pairs(), model.disabled_pairs());
  EXPECT_EQ(self_collision_pairs(same).size(), 42u);
}

// ---- bad input: each message names the file, the element and the culprit ----

TEST(SrdfErrors, MissingFile) {
  TempDir dir;
  const std::string missing = (dir.path / "nope.srdf").string();
  expect_error_naming([&] { read_srdf_disabled_collisions(missing); }, {missing, "cannot open"});
}

TEST(SrdfErrors, MalformedXml) {
  TempDir dir;
  const std::string path =
      dir.write("bad.srdf", "<robot name=\"r\">\n<disable_collisions link1=\"a\" link2=\"b\">\n</robot>\n");
  expect_error_naming([&] { read_srdf_disabled_collisions(path); }, {path, "malformed XML", "tinyxml2"});
  const std::string html = dir.write("html.srdf", "<html/>");
  expect_error_naming([&] { read_srdf_disabled_collisions(html); }, {html, "<html>", "expected <robot>"});
}

TEST(SrdfErrors, MissingOrSameLinks) {
  TempDir dir;
  std::string path =
      dir.write("m.srdf", "<robot name=\"r\">\n\n<disable_collisions link1=\"a\" reason=\"Never\"/>\n</robot>");
  expect_error_naming([&] { read_srdf_disabled_collisions(path); },
                      {path + ":3", "<disable_collisions>", "link2", "missing"});
  path = dir.write("e.srdf", "<robot name=\"r\"><disable_collisions link1=\"\" link2=\"b\"/></robot>");
  expect_error_naming([&] { read_srdf_disabled_collisions(path); }, {path, "link1", "missing or empty"});
  path = dir.write("s.srdf", "<robot name=\"r\"><disable_collisions link1=\"a\" link2=\"a\"/></robot>");
  expect_error_naming([&] { read_srdf_disabled_collisions(path); }, {path, "link1=\"a\"", "same link"});
}

TEST(SrdfErrors, UnknownLink) {
  TempDir dir;
  const RobotModel model = load_urdf(kPanda, UrdfOptions{{kRobots}});
  const std::string path = dir.write("u.srdf",
                                     "<robot name=\"panda\">\n"
                                     "  <disable_collisions link1=\"panda_link0\" link2=\"panda_link1\"/>\n"
                                     "  <disable_collisions link1=\"panda_link0\" link2=\"panda_link99\"/>\n"
                                     "</robot>\n");
  const SrdfOptions strict{true};
  expect_error_naming([&] { apply_srdf(model, path, strict); },
                      {path + ":3", "link2=\"panda_link99\"", "unknown link 'panda_link99'", "robot 'panda'"});
  const std::string first =
      dir.write("u1.srdf", "<robot><disable_collisions link1=\"wrist\" link2=\"panda_link1\"/></robot>");
  expect_error_naming([&] { apply_srdf(model, first, strict); }, {first, "unknown link 'wrist'"});

  // Not strict: the known pair is applied, the unknown one skipped and listed.
  std::vector<DisabledCollision> skipped;
  const RobotModel lenient = apply_srdf(model, path, SrdfOptions{}, &skipped);
  ASSERT_EQ(skipped.size(), 1u);
  EXPECT_EQ(skipped[0].link2, "panda_link99");
  EXPECT_EQ(skipped[0].line, 3);
  EXPECT_EQ(lenient.extra_disabled_pairs().size(), 1u);
  EXPECT_TRUE(lenient.is_extra_disabled(lenient.link_index("panda_link0"), lenient.link_index("panda_link1")));
  const std::string text = describe_skipped(skipped);
  EXPECT_NE(text.find(path + ":3"), std::string::npos) << text;
  EXPECT_NE(text.find("panda_link99"), std::string::npos) << text;
}

}  // namespace
}  // namespace clearance
