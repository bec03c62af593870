#include "slam/core/json_text.h"

#include <gtest/gtest.h>

namespace ptisim::slam {
namespace {

TEST(JsonText, InvalidUtf8IsReplacedNotThrown) {
  // A path or message with a byte that is no UTF-8 (found by fuzzing the
  // merge: its problems list quotes a corrupt report's bytes).
  const nlohmann::json j = {{"path", std::string("run\xff.json")}};
  EXPECT_THROW(j.dump(2), nlohmann::json::type_error);
  EXPECT_EQ(JsonText(j), "{\n  \"path\": \"run\xef\xbf\xbd.json\"\n}\n");
  EXPECT_EQ(JsonText({{"a", 1}}, -1), "{\"a\":1}");
}

}  // namespace
}  // namespace ptisim::slam
