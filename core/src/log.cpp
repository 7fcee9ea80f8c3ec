// Forwards plugin log messages to spdlog.
#include "flumen/log.hpp"

#include <spdlog/spdlog.h>

namespace flumen {

void log_info(const std::string& message) {
  spdlog::info("{}", message);
}
void log_warning(const std::string& message) {
  spdlog::warn("{}", message);
}

}  // namespace flumen
