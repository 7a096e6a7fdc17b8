#include "clearance/robot/srdf.h"

#include <tinyxml2.h>

#include <fstream>
#include <sstream>

namespace clearance {
namespace {

[[noreturn]] void fail(const std::string& path, int line, const std::string& what) {
  throw SrdfError("srdf: " + path + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + what);
}

std::string element_text(const DisabledCollision& d) {
  return "<disable_collisions link1=\"" + d.link1 + "\" link2=\"" + d.link2 + "\">";
}

}  // namespace

std::vector<DisabledCollision> read_srdf_disabled_collisions(const std::string& path) {
  // Read the file ourselves so that "cannot open" and "malformed" are told
  // apart (tinyxml2's LoadFile reports both as errors of its own).
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, 0, "cannot open the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string xml = buffer.str();

  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    fail(path, doc.ErrorLineNum(), std::string("malformed XML (tinyxml2: ") + doc.ErrorStr() + ")");
  }
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (root == nullptr || std::string(root->Name()) != "robot") {
    fail(path, root ? root->GetLineNum() : 0,
         "malformed SRDF: root element is <" + std::string(root ? root->Name() : "") + ">, expected <robot>");
  }
  std::vector<DisabledCollision> pairs;
  for (const tinyxml2::XMLElement* e = root->FirstChildElement("disable_collisions"); e != nullptr;
       e = e->NextSiblingElement("disable_collisions")) {
    DisabledCollision d;
    d.file = path;
    d.line = e->GetLineNum();
    for (const char* attribute : {"link1", "link2"}) {
      const char* value = e->Attribute(attribute);
      if (value == nullptr || *value == '\0') {
        fail(path, d.line, "<disable_collisions>: attribute " + std::string(attribute) + " is missing or empty");
      }
      (std::string(attribute) == "link1" ? d.link1 : d.link2) = value;
    }
    if (const char* reason = e->Attribute("reason")) d.reason = reason;
    if (d.link1 == d.link2) fail(path, d.line, element_text(d) + ": link1 and link2 are the same link");
    pairs.push_back(std::move(d));
  }
  return pairs;
}

RobotModel with_disabled_collisions(const RobotModel& model, const std::vector<DisabledCollision>& pairs,
                                    const SrdfOptions& options, std::vector<DisabledCollision>* skipped) {
  std::vector<std::pair<int, int>> disabled = model.extra_disabled_pairs();
  if (skipped != nullptr) skipped->clear();
  for (const DisabledCollision& d : pairs) {
    const int a = model.find_link(d.link1);
    const int b = model.find_link(d.link2);
    if (a >= 0 && b >= 0) {
      disabled.emplace_back(a, b);
      continue;
    }
    if (options.strict) {
      const std::string& name = a < 0 ? d.link1 : d.link2;
      fail(d.file, d.line, element_text(d) + ": unknown link '" + name + "' (robot '" + model.name() + "')");
    }
    if (skipped != nullptr) skipped->push_back(d);
  }
  return RobotModel(model.name(), model.links(), model.joints(), std::move(disabled));
}

RobotModel apply_srdf(const RobotModel& model, const std::string& srdf_path, const SrdfOptions& options,
                      std::vector<DisabledCollision>* skipped) {
  return with_disabled_collisions(model, read_srdf_disabled_collisions(srdf_path), options, skipped);
}

std::string describe_skipped(const std::vector<DisabledCollision>& skipped) {
  std::string text;
  for (const DisabledCollision& d : skipped) {
    text += d.file + ":" + std::to_string(d.line) + ": " + element_text(d) + " names a link the robot lacks\n";
  }
  return text;
}

std::vector<std::pair<int, int>> self_collision_pairs(const RobotModel& model) {
  std::vector<std::pair<int, int>> pairs;
  const std::vector<Link>& links = model.links();
  for (int i = 0; i < model.num_links(); ++i) {
    if (links[static_cast<std::size_t>(i)].collisions.empty()) continue;
    for (int j = i + 1; j < model.num_links(); ++j) {
      if (links[static_cast<std::size_t>(j)].collisions.empty() || model.is_disabled(i, j)) continue;
      pairs.emplace_back(i, j);
    }
  }
  return pairs;
}

}  // namespace clearance
