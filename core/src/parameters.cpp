// Parameter specs, shorthands and typed access to validated values.
#include "flumen/parameters.hpp"

#include <sstream>

#include "flumen/error.hpp"

namespace flumen {

const char* to_string(ParameterType type) {
  switch (type) {
    case ParameterType::number:
      return "number";
    case ParameterType::integer:
      return "integer";
    case ParameterType::boolean:
      return "boolean";
    case ParameterType::string:
      return "string";
    case ParameterType::choice:
      return "choice";
    case ParameterType::vector:
      return "vector";
  }
  return "?";
}

ParameterSpec number(std::string key, double default_value, std::string unit, std::string doc,
                     double min, double max) {
  ParameterSpec s;
  s.key = std::move(key);
  s.type = ParameterType::number;
  s.default_value = default_value;
  s.unit = std::move(unit);
  s.doc = std::move(doc);
  s.min = min;
  s.max = max;
  return s;
}

ParameterSpec integer(std::string key, long default_value, std::string doc, long min, long max) {
  ParameterSpec s;
  s.key = std::move(key);
  s.type = ParameterType::integer;
  s.default_value = default_value;
  s.unit.assign(1, '-');
  s.doc = std::move(doc);
  s.min = static_cast<double>(min);
  s.max = static_cast<double>(max);
  return s;
}

ParameterSpec boolean(std::string key, bool default_value, std::string doc) {
  ParameterSpec s;
  s.key = std::move(key);
  s.type = ParameterType::boolean;
  s.default_value = default_value;
  s.unit.assign(1, '-');
  s.doc = std::move(doc);
  return s;
}

ParameterSpec text(std::string key, std::string default_value, std::string doc) {
  ParameterSpec s;
  s.key = std::move(key);
  s.type = ParameterType::string;
  s.default_value = std::move(default_value);
  s.unit.assign(1, '-');
  s.doc = std::move(doc);
  return s;
}

ParameterSpec choice(std::string key, std::string default_value, std::vector<std::string> choices,
                     std::string doc) {
  ParameterSpec s;
  s.key = std::move(key);
  s.type = ParameterType::choice;
  s.default_value = std::move(default_value);
  s.choices = std::move(choices);
  s.unit.assign(1, '-');
  s.doc = std::move(doc);
  return s;
}

ParameterSpec vector(std::string key, std::vector<double> default_value, std::string unit,
                     std::string doc, int size) {
  ParameterSpec s;
  s.key = std::move(key);
  s.type = ParameterType::vector;
  s.default_value = std::move(default_value);
  s.unit = std::move(unit);
  s.doc = std::move(doc);
  s.vector_size = size;
  return s;
}

ParameterSpec rotation(std::string key, std::string unit, std::string doc) {
  return vector(std::move(key), {}, std::move(unit), std::move(doc), kRotationSize);
}

ParameterSpec required(ParameterSpec spec) {
  spec.required = true;
  return spec;
}

const ParameterValue& Parameters::at(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end())
    throw InputError("internal: parameter '" + key + "' is not in the schema");
  return it->second;
}

double Parameters::number(const std::string& key) const {
  const auto& v = at(key);
  if (auto* d = std::get_if<double>(&v)) return *d;
  if (auto* l = std::get_if<long>(&v)) return static_cast<double>(*l);
  throw InputError("internal: parameter '" + key + "' is not a number");
}
long Parameters::integer(const std::string& key) const {
  return std::get<long>(at(key));
}
bool Parameters::boolean(const std::string& key) const {
  return std::get<bool>(at(key));
}
const std::string& Parameters::string(const std::string& key) const {
  return std::get<std::string>(at(key));
}
const std::vector<double>& Parameters::vector(const std::string& key) const {
  return std::get<std::vector<double>>(at(key));
}

std::string format_value(const ParameterValue& value) {
  std::ostringstream os;
  os.precision(12);
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>) {
          os << (v ? "true" : "false");
        } else if constexpr (std::is_same_v<T, std::string>) {
          os << '"' << v << '"';
        } else if constexpr (std::is_same_v<T, std::vector<double>>) {
          os << '[';
          for (std::size_t k = 0; k < v.size(); ++k) os << (k ? ", " : "") << v[k];
          os << ']';
        } else {
          os << v;
        }
      },
      value);
  return os.str();
}

}  // namespace flumen
