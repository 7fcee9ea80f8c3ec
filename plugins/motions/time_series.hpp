// A motion sampled in time (a CSV file of named columns), interpolated by natural cubic
// splines so that velocity and acceleration are continuous.
#pragma once

#include <string>
#include <vector>

namespace flumen::motions {

// Columns y_k(t) sampled at increasing times t_0 < ... < t_n, each interpolated by the
// natural cubic spline (second derivative 0 at both ends; Press et al., Numerical Recipes,
// 3rd ed., section 3.3; docs/physics/motion.md, 6.3). Before t_0 and after t_n the end
// values hold, with rates 0.
class TimeSeries {
 public:
  struct Sample {
    double value = 0, rate = 0, second_rate = 0;
  };
  // Reads `path`: a header row of column names (one must be "t"), then rows of numbers;
  // blank lines and lines starting with '#' are skipped. `columns` are the names kept, in
  // this order. Throws an InputError naming the file and line.
  static TimeSeries read(const std::string& path, const std::vector<std::string>& columns);
  // From samples directly: t and one vector of values per column.
  TimeSeries(std::vector<double> t, std::vector<std::vector<double>> columns);
  TimeSeries() = default;

  int columns() const { return static_cast<int>(y_.size()); }
  Sample at(int column, double t) const;

 private:
  std::vector<double> t_;
  std::vector<std::vector<double>> y_, m_;  // values and second derivatives per column
};

}  // namespace flumen::motions
