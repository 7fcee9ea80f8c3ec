// Parameter schemas that components declare, and the validated values they receive.
#pragma once

#include <limits>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace flumen {

enum class ParameterType { number, integer, boolean, string, choice, vector };

const char* to_string(ParameterType type);

// A value of one parameter; vectors are lists of numbers (e.g. a point in 2D or 3D).
using ParameterValue = std::variant<double, long, bool, std::string, std::vector<double>>;

// One entry of a component's schema: what the scene may set, with unit, range and doc.
struct ParameterSpec {
  std::string key;
  ParameterType type = ParameterType::number;
  std::string unit;  // SI unit, "-" for dimensionless
  std::string doc;   // one line
  bool required = false;
  ParameterValue default_value = 0.0;  // used when not required and absent
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  std::vector<std::string> choices;  // for ParameterType::choice
  // 0: any length; -1: the scene dimension; kRotationSize: an angular quantity, a number
  // in 2D (about z) and 3 numbers in 3D (its value then has 1 or 3 entries).
  int vector_size = 0;
};

using Schema = std::vector<ParameterSpec>;

// Shorthands used by components to declare their schemas.
ParameterSpec number(std::string key, double default_value, std::string unit, std::string doc,
                     double min = -std::numeric_limits<double>::infinity(),
                     double max = std::numeric_limits<double>::infinity());
ParameterSpec integer(std::string key, long default_value, std::string doc, long min, long max);
ParameterSpec boolean(std::string key, bool default_value, std::string doc);
ParameterSpec text(std::string key, std::string default_value, std::string doc);
ParameterSpec choice(std::string key, std::string default_value, std::vector<std::string> choices,
                     std::string doc);
ParameterSpec vector(std::string key, std::vector<double> default_value, std::string unit,
                     std::string doc, int size = -1);
ParameterSpec required(ParameterSpec spec);
inline constexpr int kRotationSize = -2;
// An angular velocity or angle: a number in 2D (about z), 3 numbers in 3D.
ParameterSpec rotation(std::string key, std::string unit, std::string doc);

// Validated parameter values of one component (every schema key is present).
class Parameters {
 public:
  Parameters() = default;
  explicit Parameters(std::map<std::string, ParameterValue> values) : values_(std::move(values)) {}

  double number(const std::string& key) const;
  long integer(const std::string& key) const;
  bool boolean(const std::string& key) const;
  const std::string& string(const std::string& key) const;
  const std::vector<double>& vector(const std::string& key) const;
  bool has(const std::string& key) const { return values_.count(key) != 0; }
  const std::map<std::string, ParameterValue>& values() const { return values_; }

 private:
  const ParameterValue& at(const std::string& key) const;
  std::map<std::string, ParameterValue> values_;
};

std::string format_value(const ParameterValue& value);

}  // namespace flumen
