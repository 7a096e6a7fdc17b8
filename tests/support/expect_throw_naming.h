#pragma once
// Setup errors must name their culprit (file, link, joint, field).

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

namespace clearance::testing {

/// Fails unless `action` throws an Error whose message contains every word.
template <typename Error>
void expect_throw_naming(const std::function<void()>& action, const std::vector<std::string>& words) {
  try {
    action();
    ADD_FAILURE() << "no exception";
  } catch (const Error& e) {
    for (const std::string& w : words) EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what();
  }
}

}  // namespace clearance::testing
