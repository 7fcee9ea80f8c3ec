// Exceptions from plugin code, rethrown as exceptions made (and owned) by the core.
#include "plugin_errors.hpp"

#include <exception>
#include <new>
#include <stdexcept>
#include <utility>

#include "flumen/error.hpp"
#include "flumen/scene.hpp"

namespace flumen {
namespace {

// Splits "/key: text" into the key path and the text; other messages have no key.
std::pair<std::string, std::string> split_key(const std::string& message) {
  if (message.empty() || message[0] != '/') return {"", message};
  const auto colon = message.find(": ");
  const auto space = message.find(' ');
  if (colon == std::string::npos || space < colon) return {"", message};
  return {message.substr(0, colon), message.substr(colon + 2)};
}

std::string type_of_unexpected(const std::exception& e) {
  // The dynamic type's mangled name would be noise; the standard ones are named.
  if (dynamic_cast<const std::bad_alloc*>(&e)) return "out of memory";
  if (dynamic_cast<const std::out_of_range*>(&e)) return "out of range";
  if (dynamic_cast<const std::invalid_argument*>(&e)) return "invalid argument";
  return "unexpected exception";
}

}  // namespace

void rethrow_setup_error(const std::string& file, const std::string& path,
                         const std::string& component) {
  const std::string who = " (" + component + ")";
  try {
    throw;
  } catch (const InputError& e) {
    const auto [key, text] = split_key(e.what());
    std::string message = text;
    // A component that names itself already need not be named twice.
    if (message.find(component) == std::string::npos) message += who;
    throw InputError(scene_error(file, path + key, message));
  } catch (const SimulationError& e) {
    throw SimulationError("setting up " + component + " (" + file + ":" + path + "): " + e.what());
  } catch (const std::exception& e) {
    throw InputError(scene_error(file, path, type_of_unexpected(e) + ": " + e.what() + who));
  } catch (...) {
    throw InputError(scene_error(file, path, "unexpected exception of unknown type" + who));
  }
}

void rethrow_run_error(const std::string& file, const std::string& path, const std::string& where) {
  try {
    throw;
  } catch (const InputError& e) {
    const auto [key, text] = split_key(e.what());
    throw InputError(scene_error(file, path + key, where + ": " + text));
  } catch (const SimulationError& e) {
    throw SimulationError(where + ": " + e.what());
  } catch (const std::exception& e) {
    throw SimulationError(where + ": " + type_of_unexpected(e) + ": " + e.what());
  } catch (...) {
    throw SimulationError(where + ": unexpected exception of unknown type");
  }
}

}  // namespace flumen
