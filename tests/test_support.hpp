// Helpers shared by tests: running the flumen binary, temporary folders, scene files.
#pragma once

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace flumen::test {

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs the flumen binary built with the tests, with the build's plugin folder only.
inline CommandResult run_flumen(const std::string& args) {
  const std::string cmd =
      std::string("FLUMEN_PLUGIN_PATH= ") + FLUMEN_BINARY + " " + args + " 2>&1";
  CommandResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// A fresh empty folder under the system temp dir, removed at destruction.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("flumen_test_" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

inline nlohmann::json dambreak_scene() {
  return read_json(std::string(FLUMEN_SOURCE_DIR) + "/configs/dambreak2d.json");
}

// A scene file written from JSON into a temporary folder.
struct SceneFile {
  TempDir dir;
  std::string path;
  explicit SceneFile(const nlohmann::json& scene) : path(dir.file("scene.json")) {
    write_text(path, scene.dump(2));
  }
};

// A shipped scene with its frames switched off, as JSON to modify.
inline nlohmann::json shipped_scene(const std::string& name) {
  auto json = read_json(std::string(FLUMEN_SOURCE_DIR) + "/configs/" + name);
  json["output"]["frame_interval"] = 0;
  return json;
}

}  // namespace flumen::test
