// Turning an exception thrown by plugin code into the one message the user sees.
#pragma once

#include <string>

namespace flumen {

// Call inside a catch block around a plugin's constructor or setup(): rethrows the
// exception in flight as a core-made InputError "file:/path[/key]: message (component)".
// A message that starts with "/key:" names a key of the component's block, which is
// appended to `path`. A SimulationError stays one (exit code 3); any other exception
// becomes an InputError that says it was unexpected.
[[noreturn]] void rethrow_setup_error(const std::string& file, const std::string& path,
                                      const std::string& component);

// Call inside a catch block around plugin code run during the time loop: rethrows the
// exception in flight as a core-made SimulationError "<where>: message", where `where`
// names the step, time and stage. An InputError stays one, with the scene path of the
// component in front ("file:/components/2: <where>: message").
[[noreturn]] void rethrow_run_error(const std::string& file, const std::string& path,
                                    const std::string& where);

}  // namespace flumen
