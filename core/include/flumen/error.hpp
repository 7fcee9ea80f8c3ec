// Exceptions that carry a user-facing message naming the place of the problem.
#pragma once

#include <stdexcept>
#include <string>

namespace flumen {

// Bad input: scene, parameters, files, plugins. Reported as one line, exit code 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

// A run that went wrong (non-finite state, particle out of domain). Exit code 3.
class SimulationError : public std::runtime_error {
 public:
  explicit SimulationError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace flumen
