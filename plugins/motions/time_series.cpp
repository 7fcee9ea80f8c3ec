// Reading and spline interpolation of a sampled motion.
#include "time_series.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "flumen/error.hpp"

namespace flumen::motions {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(trim(cell));
  return out;
}

// Second derivatives of the natural cubic spline through (t_i, y_i): the tridiagonal
// system h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1}
//   = 6 ((y_{i+1} - y_i)/h_i - (y_i - y_{i-1})/h_{i-1}),  M_0 = M_n = 0,
// solved by the Thomas algorithm (Numerical Recipes, 3rd ed., 3.3).
std::vector<double> second_derivatives(const std::vector<double>& t, const std::vector<double>& y) {
  const std::size_t n = t.size();
  std::vector<double> m(n, 0.0), c(n, 0.0), d(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
    const double rhs = 6 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
    const double diag = 2 * (h0 + h1) - (i > 1 ? h0 * c[i - 1] : 0.0);
    c[i] = h1 / diag;
    d[i] = (rhs - (i > 1 ? h0 * d[i - 1] : 0.0)) / diag;
  }
  for (std::size_t i = n - 1; i-- > 1;) m[i] = d[i] - c[i] * m[i + 1];
  return m;
}

}  // namespace

TimeSeries::TimeSeries(std::vector<double> t, std::vector<std::vector<double>> columns)
    : t_(std::move(t)), y_(std::move(columns)) {
  for (const auto& y : y_) m_.push_back(second_derivatives(t_, y));
}

TimeSeries TimeSeries::read(const std::string& path, const std::vector<std::string>& columns) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot open the time series '" + path + "'");
  std::string line;
  int number = 0;
  std::vector<std::string> header;
  std::vector<double> t;
  std::vector<std::vector<double>> y(columns.size());
  std::vector<int> index;
  int t_index = -1;
  auto where = [&] { return path + ", line " + std::to_string(number) + ": "; };
  while (std::getline(in, line)) {
    ++number;
    const std::string s = trim(line);
    if (s.empty() || s[0] == '#') continue;
    const auto cells = split(s);
    if (header.empty()) {
      header = cells;
      for (std::size_t k = 0; k < header.size(); ++k)
        if (header[k] == "t") t_index = static_cast<int>(k);
      std::string names;
      for (const auto& h : header) names += (names.empty() ? "" : ", ") + h;
      if (t_index < 0)
        throw InputError(where() + "the header has no column \"t\" (columns: " + names + ")");
      for (const auto& c : columns) {
        const auto it = std::find(header.begin(), header.end(), c);
        if (it == header.end())
          throw InputError(where() + "the header has no column \"" + c + "\" (columns: " + names +
                           ")");
        index.push_back(static_cast<int>(it - header.begin()));
      }
      continue;
    }
    if (cells.size() != header.size())
      throw InputError(where() + "expected " + std::to_string(header.size()) + " values, found " +
                       std::to_string(cells.size()));
    std::vector<double> row(cells.size());
    for (std::size_t k = 0; k < cells.size(); ++k) {
      std::size_t used = 0;
      try {
        row[k] = std::stod(cells[k], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != cells[k].size() || cells[k].empty() || !std::isfinite(row[k]))
        throw InputError(where() + "'" + cells[k] + "' in column \"" + header[k] +
                         "\" is not a finite number");
    }
    if (!t.empty() && !(row[t_index] > t.back()))
      throw InputError(where() + "t = " + cells[t_index] + " does not increase");
    t.push_back(row[t_index]);
    for (std::size_t c = 0; c < columns.size(); ++c) y[c].push_back(row[index[c]]);
  }
  if (t.size() < 2) throw InputError(path + ": a time series needs at least two rows of samples");
  return TimeSeries(std::move(t), std::move(y));
}

TimeSeries::Sample TimeSeries::at(int column, double t) const {
  const auto& y = y_[column];
  const auto& m = m_[column];
  if (t <= t_.front()) return {y.front(), 0, 0};
  if (t >= t_.back()) return {y.back(), 0, 0};
  const std::size_t i = std::upper_bound(t_.begin(), t_.end(), t) - t_.begin() - 1;
  // y = a y_i + b y_{i+1} + ((a^3 - a) M_i + (b^3 - b) M_{i+1}) h^2/6 (Numerical Recipes 3.3).
  const double h = t_[i + 1] - t_[i], a = (t_[i + 1] - t) / h, b = 1 - a;
  return {
      a * y[i] + b * y[i + 1] + ((a * a * a - a) * m[i] + (b * b * b - b) * m[i + 1]) * h * h / 6,
      (y[i + 1] - y[i]) / h + ((1 - 3 * a * a) * m[i] + (3 * b * b - 1) * m[i + 1]) * h / 6,
      a * m[i] + b * m[i + 1]};
}

}  // namespace flumen::motions
