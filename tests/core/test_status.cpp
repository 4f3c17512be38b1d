#include "robopack/core/error.hpp"
#include "robopack/core/status.hpp"

#include <gtest/gtest.h>

namespace robopack {
namespace {

TEST(Status, NamesRoundTripAndUnknownNamesThrow) {
  for (const Status s : {Status::ok, Status::partial, Status::failed}) EXPECT_EQ(parse_status(to_string(s)), s);
  EXPECT_EQ(to_string(Status::partial), "partial");
  EXPECT_THROW(parse_status("complete"), Error);
}

TEST(Status, WorstOrdersFailedOverPartialOverOk) {
  EXPECT_EQ(worst(Status::ok, Status::ok), Status::ok);
  EXPECT_EQ(worst(Status::ok, Status::partial), Status::partial);
  EXPECT_EQ(worst(Status::failed, Status::partial), Status::failed);
  EXPECT_EQ(worst(Status::partial, Status::failed), Status::failed);
}

TEST(Status, CountsGiveOkPartialFailed) {
  EXPECT_EQ(status_of_count(5, 5), Status::ok);
  EXPECT_EQ(status_of_count(4, 5), Status::partial);
  EXPECT_EQ(status_of_count(0, 5), Status::failed);
  EXPECT_EQ(status_of_count(0, 0), Status::failed);
}

TEST(Status, ExitCodesFollowTheDocumentedScheme) {
  EXPECT_EQ(exit_code(Status::ok), 0);
  EXPECT_EQ(exit_code(Status::partial), 2);
  EXPECT_EQ(exit_code(Status::failed), 3);
  EXPECT_EQ(kExitError, 1);
  EXPECT_EQ(kExitInterrupted, 130);
}

}  // namespace
}  // namespace robopack
