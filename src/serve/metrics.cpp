#include "robopack/serve/metrics.hpp"

#include <cstdio>
#include <sstream>
#include <vector>

namespace robopack::serve {

namespace {
std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}
/// A label value escaped as the text format asks (backslash, double quote, newline).
std::string label(const std::string& v) {
  std::string out;
  for (char c : v) {
    if (c == '\\' || c == '"') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out;
}
}  // namespace

void Metrics::record(const std::string& route, int code, double latency_s) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++requests_[{route, code}];
  if (latency_s < 0) return;
  Histogram& h = latency_[route];
  std::size_t b = 0;
  while (b < kBuckets.size() && latency_s > kBuckets[b]) ++b;
  if (b < kBuckets.size()) ++h.counts[b];
  ++h.count;
  h.sum += latency_s;
}

void Metrics::job_finished(const std::string& state) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++jobs_finished_[state];
}

std::string Metrics::text(const std::function<std::vector<Gauge>()>& gauges) const {
  std::ostringstream out;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    out << "# HELP robopack_http_requests_total HTTP requests answered, by route and status code.\n"
           "# TYPE robopack_http_requests_total counter\n";
    for (const auto& [key, n] : requests_)
      out << "robopack_http_requests_total{route=\"" << label(key.first) << "\",code=\"" << key.second << "\"} "
          << n << "\n";
    out << "# HELP robopack_http_request_duration_seconds Time from a request's first byte read to its "
           "response, by route.\n"
           "# TYPE robopack_http_request_duration_seconds histogram\n";
    for (const auto& [route, h] : latency_) {
      const std::string r = label(route);
      std::uint64_t cumulative = 0;
      for (std::size_t b = 0; b < kBuckets.size(); ++b) {
        cumulative += h.counts[b];
        out << "robopack_http_request_duration_seconds_bucket{route=\"" << r << "\",le=\"" << number(kBuckets[b])
            << "\"} " << cumulative << "\n";
      }
      out << "robopack_http_request_duration_seconds_bucket{route=\"" << r << "\",le=\"+Inf\"} " << h.count << "\n"
          << "robopack_http_request_duration_seconds_sum{route=\"" << r << "\"} " << number(h.sum) << "\n"
          << "robopack_http_request_duration_seconds_count{route=\"" << r << "\"} " << h.count << "\n";
    }
    out << "# HELP robopack_jobs_finished_total Jobs that left a worker since the server started, by the "
           "state they ended in.\n"
           "# TYPE robopack_jobs_finished_total counter\n";
    for (const auto& [state, n] : jobs_finished_)
      out << "robopack_jobs_finished_total{state=\"" << label(state) << "\"} " << n << "\n";
  }
  if (gauges) {
    for (const Gauge& g : gauges()) {
      out << "# HELP " << g.name << " " << g.help << "\n# TYPE " << g.name << " gauge\n";
      for (const auto& [labels, v] : g.values)
        out << g.name << (labels.empty() ? "" : "{" + labels + "}") << " " << number(v) << "\n";
    }
  }
  return out.str();
}

}  // namespace robopack::serve
