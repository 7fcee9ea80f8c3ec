// Logging for plugins without a dependency on spdlog (the core forwards to it).
#pragma once

#include <string>

namespace flumen {

void log_info(const std::string& message);
void log_warning(const std::string& message);

}  // namespace flumen
