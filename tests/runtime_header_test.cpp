// The runtime's public header is the runtime: it compiles on its own and brings in no model
// evaluator. This file includes brdfbake/runtime.h alone; the alias below would clash with
// brdfbake::models::Lambert (and fail to compile) if runtime.h included brdfbake/models.h.
#include "brdfbake/runtime.h"

#include <gtest/gtest.h>

namespace brdfbake::models {
using Lambert = int;
}

namespace brdfbake::test {
namespace {

TEST(RuntimeHeader, StandsAloneWithoutTheModelEvaluators) {
  Library lib;
  std::string error;
  EXPECT_FALSE(lib.open("/nonexistent/materials.brdfbake", &error));
  EXPECT_NE(error.find("/nonexistent/materials.brdfbake"), std::string::npos) << error;
  EXPECT_EQ(lib.find("anything"), nullptr);
  static_assert(sizeof(models::Lambert) == sizeof(int), "the alias above is this file's own");
}

}  // namespace
}  // namespace brdfbake::test
