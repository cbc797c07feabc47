// The fast history writer prints exactly the object history_row_to_json builds, for seeded
// rows with every status, missing numbers and awkward text.
#include "daemon/cli/record_json.hpp"

#include <gtest/gtest.h>

#include <random>

#include "tests/store/random_result.hpp"

namespace gravitas::daemon::cli {
namespace {

using nlohmann::json;

TEST(HistoryRowJson, FastWriterMatchesTheJsonObject) {
  const std::vector<std::string> texts{"",
                                       "plain",
                                       "comma, \"quote\" and \\ backslash",
                                       "line\nbreak\ttab\r\x01\x1f",
                                       "degree \xc2\xb0 and \xe2\x9c\x93",
                                       "emoji \xf0\x9f\x94\xa7"};
  const std::uint64_t seed = 31;
  std::mt19937_64 rng(seed);
  for (int i = 0; i < 500; ++i) {
    SCOPED_TRACE("seed " + std::to_string(seed) + " row " + std::to_string(i));
    const auto result = test::random_result(rng(), 6, 0);
    store::HistoryRow row;
    row.cycle = static_cast<store::CycleId>(rng() % 1000000);
    row.device_id = texts[rng() % texts.size()];
    row.model = result.device;
    row.method = result.method;
    row.cycle_status = result.status;
    row.started_unix_s = 1.7e9 + static_cast<double>(rng() % 100000000) / 7.0;
    row.result = result.joints[rng() % result.joints.size()];
    row.result.reason = texts[rng() % texts.size()];
    if (i % 50 == 0) {
      row.result.polynomial.clear();
      row.started_unix_s = 1.7e9;  // an integral time stays a floating-point number
    }
    std::string text;
    append_history_row_json(text, row);
    const json parsed = json::parse(text);
    EXPECT_EQ(parsed, history_row_to_json(row)) << text;
    EXPECT_TRUE(parsed.at("started_unix_s").is_number_float());
  }
}

TEST(HistoryRowJson, InvalidUtf8BecomesAReplacementCharacter) {
  store::HistoryRow row;
  row.result.reason = "bad \xff byte";
  std::string text;
  append_history_row_json(text, row);
  EXPECT_EQ(json::parse(text).at("reason"), "bad \xef\xbf\xbd byte");
}

}  // namespace
}  // namespace gravitas::daemon::cli
