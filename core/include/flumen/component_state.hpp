// The private state of a component that a checkpoint keeps (Component::save_state).
#pragma once

#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace flumen {

// Named numbers and arrays of numbers: what a component changes during a run and reads
// later, beyond its particle fields (which the core keeps itself): a probe's next sample
// time, the time of the previous evaluation, a counter. Integers up to 2^53 are exact.
class ComponentState {
 public:
  void put(const std::string& key, double value) { entries_[key] = {value}; }
  void put(const std::string& key, std::span<const double> values) {
    entries_[key].assign(values.begin(), values.end());
  }
  bool has(const std::string& key) const { return entries_.count(key) != 0; }
  // The value saved under `key`; throws std::runtime_error naming the key when absent.
  double number(const std::string& key) const {
    const auto& v = at(key);
    if (v.size() != 1) throw std::runtime_error("state entry '" + key + "' is not one number");
    return v[0];
  }
  long integer(const std::string& key) const { return static_cast<long>(number(key)); }
  const std::vector<double>& numbers(const std::string& key) const { return at(key); }
  const std::map<std::string, std::vector<double>>& entries() const { return entries_; }

 private:
  const std::vector<double>& at(const std::string& key) const {
    const auto it = entries_.find(key);
    if (it == entries_.end())
      throw std::runtime_error("the checkpoint holds no state entry '" + key + "'");
    return it->second;
  }
  std::map<std::string, std::vector<double>> entries_;
};

}  // namespace flumen
