#pragma once
/// @file
/// The service's counters in the Prometheus text exposition format (version 0.0.4): requests by
/// route and code, request latency histograms by route, and gauges read at scrape time (queue
/// depth, jobs by state). Thread-safe.

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <utility>

namespace robopack::serve {

class Metrics {
 public:
  /// Upper bounds of the latency histogram's buckets [s] (plus +Inf).
  static constexpr std::array<double, 14> kBuckets = {0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1,
                                                      0.25,  0.5,    1.0,   2.5,  5.0,   10.0, 30.0};

  /// One request answered: its route template (e.g. "/v1/jobs/{id}"), status code and, when
  /// known (latency_s >= 0), the time from its first byte read to its response.
  void record(const std::string& route, int code, double latency_s);

  /// A job left the worker with this state (done, failed, cancelled).
  void job_finished(const std::string& state);

  /// The whole text, with the gauges `gauges` gives (name, help, labels -> value), read at the
  /// time of the scrape.
  struct Gauge {
    std::string name, help;
    std::map<std::string, double> values;  ///< Label text (`state="queued"`, or "") -> value.
  };
  std::string text(const std::function<std::vector<Gauge>()>& gauges) const;

 private:
  struct Histogram {
    std::array<std::uint64_t, kBuckets.size()> counts{};  ///< Not cumulative; summed at scrape.
    std::uint64_t count = 0;
    double sum = 0;
  };
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, int>, std::uint64_t> requests_;
  std::map<std::string, Histogram> latency_;
  std::map<std::string, std::uint64_t> jobs_finished_;
};

}  // namespace robopack::serve
