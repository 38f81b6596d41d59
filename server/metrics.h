#ifndef KENNING_SERVER_METRICS_H_
#define KENNING_SERVER_METRICS_H_

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace kenning::server {

//! Request counters by route and status and latency histograms by route, in
//! Prometheus text format. Thread-safe; Record costs one short lock.
class Metrics {
 public:
  //! Upper bounds of the latency buckets, seconds.
  static constexpr std::array<double, 12> kBuckets = {0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025,
                                                      0.05,   0.1,   0.25,   0.5,   1,    5};

  void Record(const std::string& method, const std::string& route, int status, double seconds);
  //! A gauge or a counter whose value is read at scrape time from whoever
  //! keeps it (prompts open, memory size, reference-scan passes).
  void AddGauge(std::string name, std::string help, std::function<double()> value);
  void AddCounter(std::string name, std::string help, std::function<double()> value);
  //! A gauge with one label (`label`="value" per sample), its samples read
  //! at scrape time: memory rows per skill. Label values are escaped.
  using Samples = std::vector<std::pair<std::string, double>>;
  void AddGaugeFamily(std::string name, std::string help, std::string label,
                      std::function<Samples()> samples);
  std::string Render() const;

 private:
  struct Histogram {
    std::array<uint64_t, kBuckets.size()> counts{};
    uint64_t count = 0;
    double sum = 0;
  };
  struct Gauge {
    std::string name, type, help;
    std::function<double()> value;
  };
  struct Family {
    std::string name, help, label;
    std::function<Samples()> samples;
  };
  mutable std::mutex mu_;
  std::map<std::tuple<std::string, std::string, int>, uint64_t> requests_;
  std::map<std::pair<std::string, std::string>, Histogram> latency_;
  std::vector<Gauge> gauges_;
  std::vector<Family> families_;
};

}  // namespace kenning::server

#endif  // KENNING_SERVER_METRICS_H_
