#include <placewise/execution/executor.h>

#include <gtest/gtest.h>

#include "tests/execution/executor_contract.h"

namespace placewise::execution {
namespace {

TEST(ImmediateExecutor, PassesTheExecutorContract) {
  ImmediateExecutor executor;
  testing::ExpectExecutorContract(executor, 1e-12);
}

}  // namespace
}  // namespace placewise::execution
