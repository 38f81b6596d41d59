// A labelled gauge in the Prometheus text format (server/metrics.h): one
// sample per value, read at scrape time, label values escaped as the format
// requires (backslash, double quote, line feed).
#include <gtest/gtest.h>

#include "server/metrics.h"

namespace kenning::server {
namespace {

TEST(MetricsTest, AGaugeFamilyRendersOneEscapedSamplePerLabelValue) {
  Metrics metrics;
  int scrapes = 0;
  metrics.AddGaugeFamily("kenning_memory_rows", "Rows.", "skill", [&scrapes] {
    ++scrapes;
    return Metrics::Samples{{"default", 3}, {"say \"hi\"", 0.5}, {"a\\b\nc", 12}};
  });
  const std::string text = metrics.Render();
  EXPECT_EQ(scrapes, 1);
  EXPECT_NE(text.find("# HELP kenning_memory_rows Rows.\n# TYPE kenning_memory_rows gauge\n"
                      "kenning_memory_rows{skill=\"default\"} 3\n"
                      "kenning_memory_rows{skill=\"say \\\"hi\\\"\"} 0.5\n"
                      "kenning_memory_rows{skill=\"a\\\\b\\nc\"} 12\n"),
            std::string::npos)
      << text;
}

}  // namespace
}  // namespace kenning::server
