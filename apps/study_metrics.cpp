// The metric of a finished run: the error of a probe against reference data, or a figure
// of its summary.json.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "flumen/error.hpp"
#include "study_model.hpp"

namespace flumen::study {

namespace {

std::vector<std::vector<double>> read_numeric_csv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    bool numeric = true;
    while (std::getline(ss, cell, ',')) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str()) numeric = false;
      row.push_back(v);
    }
    if (numeric) rows.push_back(row);
  }
  return rows;
}

// Mean relative deviation of the scaled probe column from the reference over the window
// (the probe linearly interpolated at the reference times); NaN if it does not cover it.
// With by_peak: the mean absolute deviation over the largest |reference| in the window
// (for signals that pass through zero, such as a wall pressure before the impact).
double probe_reference_error(const Metric& m, const fs::path& run) {
  const std::string probe = (run / "probes" / (m.probe + ".csv")).string();
  std::ifstream in(probe);
  std::string header;
  while (std::getline(in, header) && (header.empty() || header[0] == '#')) {
  }
  std::vector<std::string> names;
  std::stringstream hs(header);
  for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  const auto col = std::find(names.begin(), names.end(), m.column) - names.begin();
  if (col >= std::ptrdiff_t(names.size())) return NAN;
  const auto sim = read_numeric_csv(probe);
  const auto ref = read_numeric_csv(m.reference);
  double sum = 0, peak = 0;
  int n = 0;
  for (const auto& r : ref) {
    const double T = r.at(m.ref_t), V = r.at(m.ref_v);
    if (T < m.window_lo || T > m.window_hi) continue;
    std::size_t k = 1;
    while (k < sim.size() && sim[k][0] * m.time_scale < T) ++k;
    if (k >= sim.size() || sim[k - 1][0] * m.time_scale > T) return NAN;
    const double t0 = sim[k - 1][0] * m.time_scale, t1 = sim[k][0] * m.time_scale;
    const double w = t1 > t0 ? (T - t0) / (t1 - t0) : 0;
    const double v = ((1 - w) * sim[k - 1][col] + w * sim[k][col]) * m.value_scale;
    sum += m.by_peak ? std::abs(v - V) : std::abs(v - V) / std::abs(V);
    peak = std::max(peak, std::abs(V));
    ++n;
  }
  if (!n) return NAN;
  return m.by_peak ? sum / n / peak : sum / n;
}

}  // namespace

json read_summary(const fs::path& run) {
  std::ifstream in(run / "summary.json");
  if (!in) return json();
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    return json();
  }
}

double metric_of(const Study& s, const fs::path& run, const json& summary) {
  return metric_value(s.metric, run, summary);
}

double metric_value(const Metric& m, const fs::path& run, const json& summary) {
  if (m.type == "probe_reference") return probe_reference_error(m, run);
  try {
    return summary.at(json::json_pointer(m.pointer)).get<double>();
  } catch (const json::exception&) {
    return NAN;
  }
}

}  // namespace flumen::study
