// A test suite's shared set-up (SetUpTestSuite) that can fail. GoogleTest turns a fatal failure
// there into skipped tests, and ctest counts skipped tests as passing, so a set-up that could not
// simulate its dataset (a full disk, say) would pass CI. The set-up records what failed here
// instead, and every test's SetUp() fails on it.
#pragma once

#include <gtest/gtest.h>

#include <string>

namespace galio::test {

class SuiteSetup {
 public:
  void Reset() { error_.clear(); }
  // Records `what` (the first failure only) unless ok; returns ok, so a set-up can stop.
  bool Require(bool ok, const std::string& what) {
    if (!ok && error_.empty()) error_ = what;
    return ok;
  }
  // In each test's SetUp().
  void Check() const { ASSERT_TRUE(error_.empty()) << "the suite's set-up failed: " << error_; }

 private:
  std::string error_;
};

}  // namespace galio::test
