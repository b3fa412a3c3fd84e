// ModelId, the file format's Model enum and the catalogue a library names models from agree:
// the same number names the same model in all three (the runtime's static_asserts check the
// values; this checks the names the catalogue and the schema give them).
#include <gtest/gtest.h>

#include "brdfbake/baked_library_generated.h"
#include "brdfbake/compiler/model_catalogue.h"

namespace brdfbake::test {
namespace {

TEST(ModelId, EveryCatalogueModelHasTheSchemasNameForItsNumber) {
  ASSERT_EQ(compiler::model_tables().size(), std::size_t(kModelCount));
  std::vector<bool> seen(kModelCount, false);
  for (const compiler::ModelTable& t : compiler::model_tables()) {
    const int id = static_cast<int>(t.model);
    ASSERT_LT(id, kModelCount) << t.id;
    EXPECT_FALSE(seen[id]) << t.id << " shares its number with another model";
    seen[id] = true;
    EXPECT_STREQ(fb::EnumNameModel(static_cast<fb::Model>(id)), t.id.c_str()) << "model number " << id;
  }
}

}  // namespace
}  // namespace brdfbake::test
