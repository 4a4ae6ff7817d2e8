// rigbench-cli's shared command guard (app/cli/commandSupport.h): each failure exits with its
// documented code (docs/workbench.md) and names the command.
#include <stdexcept>

#include <gtest/gtest.h>

#include "app/cli/commandSupport.h"

namespace rigbench::cli {
namespace {

struct CalibrationRunFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

int exitOf(const std::exception_ptr& thrown) {
  return guardedCommand<CalibrationRunFailed, kRunFailed>("calibrate", [&thrown] {
    if (thrown) std::rethrow_exception(thrown);
    return kOk;
  });
}

TEST(CliCommandGuard, MapsEachFailureToItsDocumentedExitCodeAndNamesTheCommand) {
  EXPECT_EQ(exitOf(nullptr), 0);
  testing::internal::CaptureStderr();
  EXPECT_EQ(exitOf(std::make_exception_ptr(CalibrationRunFailed("the arm did not move"))), 5);
  EXPECT_EQ(testing::internal::GetCapturedStderr(),
            "rigbench-cli calibrate: the arm did not move\n");
  testing::internal::CaptureStderr();
  EXPECT_EQ(exitOf(std::make_exception_ptr(std::invalid_argument("--poses: 2 < 6"))), 2);
  EXPECT_EQ(exitOf(std::make_exception_ptr(std::out_of_range("no run 9"))), 2);
  EXPECT_EQ(exitOf(std::make_exception_ptr(std::runtime_error("disk I/O error"))), 3);
  EXPECT_EQ(testing::internal::GetCapturedStderr(),
            "rigbench-cli calibrate: --poses: 2 < 6\nrigbench-cli calibrate: no run 9\n"
            "rigbench-cli calibrate: disk I/O error\n");
}

}  // namespace
}  // namespace rigbench::cli
