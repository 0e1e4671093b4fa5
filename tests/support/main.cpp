// Test main: any GoogleTest warning-level failure counts; nothing special beyond that, but one
// place to add fixtures that every test binary shares.
#include <gtest/gtest.h>

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::GTEST_FLAG(fail_if_no_test_registered) = true;
  return RUN_ALL_TESTS();
}
