// Hostile input to the URDF and mesh loaders: every reproducer of the fuzzing
// round (tests/data/fuzz-findings, README there) gives a clear error naming
// the file and the link or joint, or the right answer, within 5 s. The words
// expected come from reading each file by hand.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "clearance/robot/mesh_loader.h"
#include "clearance/robot/urdf_loader.h"
#include "support/expect_throw_naming.h"
#include "support/temp_files.h"

namespace clearance {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using testing::TempDir;

const std::string kFindings = std::string(CLEARANCE_PROJECT_DIR) + "/tests/data/fuzz-findings/";
// Each reproducer crashed, hung or ran for more than 20 s before; 5 s bounds
// the answer generously on a loaded 2-core machine.
constexpr double kMaxSeconds = 5.0;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

struct Finding {
  const char* file;
  std::vector<std::string> words;  // besides the file's path
};

void expect_refused(const std::string& path, std::vector<std::string> words) {
  SCOPED_TRACE(path);
  words.push_back(path);
  const Clock::time_point start = Clock::now();
  testing::expect_throw_naming<UrdfError>([&] { load_urdf(path); }, words);
  EXPECT_LT(seconds_since(start), kMaxSeconds);
}

TEST(UrdfHostile, JointGraphErrorsNameTheLinks) {
  const std::vector<Finding> findings = {
      {"two_parents_cycle.urdf",
       {"link 'b' has two parent joints", "joint 'j1' (line 5) from 'a'", "joint 'j3' (line 7) from 'c'"}},
      {"two_parents_cycle_ur5_hang.urdf",
       {"link 'base_link' has two parent joints", "'world_joint'", "'world_joint_second'", "from 'forearm_link'"}},
      {"two_parents_dag.urdf",
       {"link 'c' has two parent joints", "joint 'j2' (line 6) from 'a'", "joint 'j3' (line 7) from 'b'"}},
      {"self_joint_crash.urdf", {"joint 'bb'", "parent and child are the same link 'b'"}},
      {"self_joint_root_dropped.urdf", {"joint 'aa'", "parent and child are the same link 'a'"}},
      {"cycle_dropped.urdf", {"links 'c', 'd' are not reachable from the root link 'a'", "cycle"}},
  };
  for (const Finding& f : findings) expect_refused(kFindings + f.file, f.words);
}

TEST(UrdfHostile, DetachedCycleWithoutRoot) {
  TempDir dir;
  const std::string path =
      dir.write("loop.urdf",
                "<robot name=\"loop\"><link name=\"a\"/><link name=\"b\"/>"
                "<joint name=\"ab\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>"
                "<joint name=\"ba\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint></robot>");
  expect_refused(path, {"no root link", "cycle a -> b -> a"});
}

// mkchain.py 12000: links l0 .. l11999, joint j<i> from l<i-1> to l<i>.
void expect_chain(const RobotModel& model, int n) {
  ASSERT_EQ(model.links().size(), static_cast<std::size_t>(n));
  ASSERT_EQ(model.joints().size(), static_cast<std::size_t>(n - 1));
  for (int i : {0, 1, n / 2, n - 1}) {
    EXPECT_EQ(model.links()[static_cast<std::size_t>(i)].name, "l" + std::to_string(i));
  }
  EXPECT_EQ(model.joints()[static_cast<std::size_t>(n - 2)].name, "j" + std::to_string(n - 1));
  EXPECT_EQ(model.links()[static_cast<std::size_t>(n - 1)].parent_joint, n - 2);
}

// The same chain with a sphere on every link: the loader's walk (no longer
// recursive) and urdfdom's tree take 12,000 links.
TEST(UrdfHostile, DeepChainLoads) {
  constexpr int kLinks = 12000;
  std::string urdf = "<robot name=\"chain\">\n<link name=\"l0\"/>\n";
  for (int i = 1; i < kLinks; ++i) {
    const std::string l = std::to_string(i);
    urdf += "<link name=\"l" + l + "\"><collision><geometry><sphere radius=\"0.01\"/></geometry></collision></link>" +
            "<joint name=\"j" + l + "\" type=\"revolute\"><parent link=\"l" + std::to_string(i - 1) +
            "\"/><child link=\"l" + l +
            "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint>\n";
  }
  TempDir dir;
  const std::string path = dir.write("chain.urdf", urdf + "</robot>\n");
  const Clock::time_point start = Clock::now();
  const RobotModel model = load_urdf(path);
  EXPECT_LT(seconds_since(start), kMaxSeconds);
  expect_chain(model, kLinks);
}

// The reproducer itself, without geometry, loads through the walk but then
// meets RobotModel::find_adjacent_pairs, which must stay linear in the
// links for a chain of bodies without geometry.
TEST(UrdfHostile, DeepChainReproducerLoads) {
  const Clock::time_point start = Clock::now();
  const RobotModel model = load_urdf(kFindings + "deep_chain_12000.urdf");
  EXPECT_LT(seconds_since(start), kMaxSeconds);
  expect_chain(model, 12000);
}

TEST(UrdfHostile, DeepXmlRefusedBeforeParsing) {
  // 100,000 nested <x> inside link 'a', all on line 1; in the mobile
  // manipulator they sit on line 19, inside its first link.
  expect_refused(kFindings + "deep_xml_100000.urdf", {"nested deeper than 100", "line 1)"});
  expect_refused(kFindings + "deep_xml_100000_in_mm.urdf", {"nested deeper than 100", "line 19)"});
}

TEST(UrdfHostile, MeshFindingsNameFileLinkAndCause) {
  const std::vector<Finding> findings = {
      {"dae_index_token.urdf", {"link 'l1'", "dae_index_token.dae", "index '1e308' in <p>", "line 8"}},
      {"dae_index_nan.urdf", {"link 'l1'", "dae_index_nan.dae", "index 'nan' in <p>"}},
      {"dae_unit_zero.urdf", {"link 'l1'", "dae_unit_zero.dae", "<unit meter=\"0\">", "line 3"}},
      {"dae_unit_neg.urdf", {"link 'l1'", "dae_unit_neg.dae", "<unit meter=\"-1\">"}},
      // assimp's FindInvalidData drops the one-vertex mesh it reads.
      {"random_bytes_ase.urdf", {"link 'l1'", "random_bytes.ase", "No meshes remaining"}},
      {"ply_badidx.urdf", {"link 'l1'", "ply_badidx.ply", "Validation failed", "out of range"}},
      // fuzz/mesh_fuzzer.cpp: assimp 5.2 looped forever on the unknown header line.
      {"ply_bad_keyword.urdf", {"link 'l1'", "ply_bad_keyword.ply", "malformed PLY header", "line 4", "prop@rty"}},
  };
  for (const Finding& f : findings) expect_refused(kFindings + f.file, f.words);
}

// Cylinders far outside the shapes' valid range (shapes.h: sizes to 1e4 m):
// accepted before, the 1e308 one as a capsule with an infinite core that hid
// an overlapping pair (+inf instead of -0.08 m), the 1e100 one with a
// distance of +2.90 m for the same overlap.
TEST(UrdfHostile, HugeCylinderRefusedNamingTheLink) {
  const std::vector<Finding> findings = {
      {"cylinder_1e308.urdf", {"link 'a'", "cylinder length", "over the limit of 20000 m"}},
      {"cylinder_1e308_missed_collision.urdf", {"link 'left_a'", "cylinder length", "over the limit of 20000 m"}},
      {"cylinder_1e100_wrong_distance.urdf", {"link 'left_a'", "cylinder length", "1e+100"}},
  };
  for (const Finding& f : findings) expect_refused(kFindings + f.file, f.words);
}

// A shape placed beyond the coordinate range by its origin: the shape's own
// range error, with the link named.
TEST(UrdfHostile, FarOriginRefusedNamingTheLink) {
  TempDir dir;
  const std::string path = dir.write(
      "far.urdf",
      "<robot name=\"far\"><link name=\"a\"><collision><origin xyz=\"1e6 0 0\"/>"
      "<geometry><sphere radius=\"0.1\"/></geometry></collision></link></robot>");
  expect_refused(path, {"link 'a' collision 0", "Sphere.centre", "within +-100000 m"});
}

// mk_sparse_solid_3g.sh: a 3 GiB "solid" STL, sparse here too, refused by
// its size before anything reads it.
TEST(UrdfHostile, HugeMeshRefusedBySize) {
  TempDir dir;
  const std::string stl = (dir.path / "sparse_solid_3g.stl").string();
  std::ofstream(stl, std::ios::binary) << "solid big\n";
  fs::resize_file(stl, std::uintmax_t{3} << 30);
  std::ifstream in(kFindings + "mesh1_template.urdf");
  std::string urdf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  urdf.replace(urdf.find("MESHFILE"), 8, stl);
  expect_refused(dir.write("sparse_solid_3g.urdf", urdf), {"link 'l1'", stl, "3221225472 bytes", "over the limit"});
  const Clock::time_point start = Clock::now();
  testing::expect_throw_naming<MeshError>([&] { load_mesh(stl); }, {stl, "over the limit"});
  EXPECT_LT(seconds_since(start), kMaxSeconds);
}

TEST(UrdfHostile, HugeUrdfRefusedBySize) {
  TempDir dir;
  const std::string path = dir.write("huge.urdf", "<robot name=\"huge\">");
  fs::resize_file(path, std::uintmax_t{100} << 20);  // 100 MiB, over the documented 64 MiB
  expect_refused(path, {"104857600 bytes", "over the limit"});
}

}  // namespace
}  // namespace clearance
