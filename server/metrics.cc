#include "server/metrics.h"

#include <iomanip>
#include <sstream>
#include <tuple>

namespace kenning::server {
namespace {

std::string Labels(const std::string& method, const std::string& route) {
  return "method=\"" + method + "\",route=\"" + route + "\"";
}

// A label value as the text format needs it: backslash, quote and newline
// escaped.
std::string Escaped(const std::string& value) {
  std::string out;
  for (char c : value) {
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    if (c == '\\' || c == '"') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

void Metrics::Record(const std::string& method, const std::string& route, int status,
                     double seconds) {
  std::lock_guard<std::mutex> lock(mu_);
  ++requests_[{method, route, status}];
  Histogram& h = latency_[{method, route}];
  for (size_t i = 0; i < kBuckets.size(); ++i) {
    if (seconds <= kBuckets[i]) ++h.counts[i];
  }
  ++h.count;
  h.sum += seconds;
}

void Metrics::AddGauge(std::string name, std::string help, std::function<double()> value) {
  std::lock_guard<std::mutex> lock(mu_);
  gauges_.push_back({std::move(name), "gauge", std::move(help), std::move(value)});
}

void Metrics::AddCounter(std::string name, std::string help, std::function<double()> value) {
  std::lock_guard<std::mutex> lock(mu_);
  gauges_.push_back({std::move(name), "counter", std::move(help), std::move(value)});
}

void Metrics::AddGaugeFamily(std::string name, std::string help, std::string label,
                             std::function<Samples()> samples) {
  std::lock_guard<std::mutex> lock(mu_);
  families_.push_back({std::move(name), std::move(help), std::move(label), std::move(samples)});
}

std::string Metrics::Render() const {
  std::vector<Gauge> gauges;
  std::vector<Family> families;
  std::ostringstream out;
  {
    std::lock_guard<std::mutex> lock(mu_);
    gauges = gauges_;
    families = families_;
    out << "# HELP kenning_http_requests_total HTTP requests by route and status.\n"
           "# TYPE kenning_http_requests_total counter\n";
    for (const auto& [key, n] : requests_) {
      const auto& [method, route, status] = key;
      out << "kenning_http_requests_total{" << Labels(method, route) << ",status=\"" << status
          << "\"} " << n << "\n";
    }
    out << "# HELP kenning_http_request_duration_seconds Time from request to answer.\n"
           "# TYPE kenning_http_request_duration_seconds histogram\n";
    for (const auto& [key, h] : latency_) {
      std::string labels = Labels(key.first, key.second);
      for (size_t i = 0; i < kBuckets.size(); ++i) {
        out << "kenning_http_request_duration_seconds_bucket{" << labels << ",le=\"" << kBuckets[i]
            << "\"} " << h.counts[i] << "\n";
      }
      out << "kenning_http_request_duration_seconds_bucket{" << labels << ",le=\"+Inf\"} "
          << h.count << "\n";
      out << "kenning_http_request_duration_seconds_sum{" << labels << "} " << h.sum << "\n";
      out << "kenning_http_request_duration_seconds_count{" << labels << "} " << h.count << "\n";
    }
  }
  for (const Gauge& g : gauges) {
    out << "# HELP " << g.name << " " << g.help << "\n# TYPE " << g.name << " " << g.type << "\n"
        << g.name << " " << std::setprecision(15) << g.value() << "\n";
  }
  for (const Family& f : families) {
    out << "# HELP " << f.name << " " << f.help << "\n# TYPE " << f.name << " gauge\n";
    for (const auto& [value, sample] : f.samples()) {
      out << f.name << "{" << f.label << "=\"" << Escaped(value) << "\"} " << std::setprecision(15)
          << sample << "\n";
    }
  }
  return out.str();
}

}  // namespace kenning::server
