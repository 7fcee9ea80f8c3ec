// Helpers shared by tests: running the flumen binary, temporary folders, scene files.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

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
// The scenes the project ships: configs/*.json and configs/benchmarks/*.json.
inline std::vector<std::filesystem::directory_entry> shipped_scene_files() {
  std::vector<std::filesystem::directory_entry> files;
  for (const char* dir : {"/configs", "/configs/benchmarks"})
    for (const auto& e : std::filesystem::directory_iterator(std::string(FLUMEN_SOURCE_DIR) + dir))
      if (e.path().extension() == ".json") files.push_back(e);
  return files;
}

inline nlohmann::json shipped_scene(const std::string& name) {
  auto json = read_json(std::string(FLUMEN_SOURCE_DIR) + "/configs/" + name);
  json["output"]["frame_interval"] = 0;
  return json;
}

// The regression tests' faster scheme: kick-drift-kick velocity Verlet with the rates at
// the predicted end-of-step state, one rate evaluation a step, at Courant number cfl.
inline nlohmann::json predicted_velocity_verlet(double cfl) {
  return {{"type", "integrator.velocity_verlet"}, {"predict", true}, {"cfl", cfl}};
}

// The scene with its integrator replaced by that faster scheme at the scene's own Courant
// number (0.2 where it gives none).
inline nlohmann::json with_predicted_velocity_verlet(nlohmann::json json) {
  const double cfl = json["integrator"].value("cfl", 0.2);
  json["integrator"] = predicted_velocity_verlet(cfl);
  return json;
}

// The scene with fluid.continuity, fluid.momentum, viscosity.artificial,
// viscosity.laminar and diffusion.density replaced by one fluid.wcsph with the same
// options, first in the list. The rates are the same to round-off (FusedFluidPass), so a test that
// asserts physics runs faster with it and asserts the same. Call it after indexing components.
inline nlohmann::json fused_fluid_terms(nlohmann::json json) {
  nlohmann::json fused = {{"type", "fluid.wcsph"}, {"alpha", 0.0}, {"beta", 0.0}, {"delta", 0.0}};
  nlohmann::json rest = nlohmann::json::array();
  bool continuity = false, momentum = false;
  for (const auto& c : json["components"]) {
    const std::string type = c["type"];
    if (c.value("gradient_correction", false) || c.value("enabled", true) == false ||
        c.contains("name")) {
      rest.push_back(c);
      continue;
    }
    if (type == "fluid.continuity") {
      continuity = true;
      fused["continuity_form"] = c.value("form", "mass");
    } else if (type == "fluid.momentum") {
      momentum = true;
      fused["momentum_form"] = c.value("form", "density_squared");
    } else if (type == "viscosity.artificial") {
      fused["alpha"] = c.value("alpha", 0.1);
      fused["beta"] = c.value("beta", 0.0);
    } else if (type == "viscosity.laminar") {
      fused["nu"] = c.value("nu", 1e-6);
    } else if (type == "diffusion.density") {
      fused["delta"] = c.value("delta", 0.1);
      fused["diffusion_form"] = c.value("form", "fourtakas");
    } else {
      rest.push_back(c);
    }
  }
  if (!continuity || !momentum)
    throw std::runtime_error("fused_fluid_terms: the scene has no plain continuity and momentum");
  rest.insert(rest.begin(), fused);
  json["components"] = rest;
  return json;
}

// One DataArray of a VTK frame written by flumen: its Name and its decoded payload
// (without the UInt32 size header).
struct FrameArray {
  std::string name;
  int components = 1;
  std::vector<unsigned char> bytes;
  bool complete = false;  // the size header matches the payload
};

// The DataArrays of a frame's text, in file order (base64 decoded).
inline std::vector<FrameArray> frame_arrays(const std::string& vtp) {
  auto value = [](char ch) -> int {
    if (ch >= 'A' && ch <= 'Z') return ch - 'A';
    if (ch >= 'a' && ch <= 'z') return ch - 'a' + 26;
    if (ch >= '0' && ch <= '9') return ch - '0' + 52;
    if (ch == '+') return 62;
    if (ch == '/') return 63;
    return -1;
  };
  auto attribute = [&](std::size_t tag, const std::string& key) {
    const std::size_t a = vtp.find(key + "=\"", tag);
    if (a == std::string::npos) return std::string();
    const std::size_t b = vtp.find('"', a + key.size() + 2);
    return vtp.substr(a + key.size() + 2, b - a - key.size() - 2);
  };
  std::vector<FrameArray> arrays;
  for (std::size_t tag = vtp.find("<DataArray"); tag != std::string::npos;
       tag = vtp.find("<DataArray", tag + 1)) {
    FrameArray array;
    array.name = attribute(tag, "Name");
    const std::string components = attribute(tag, "NumberOfComponents");
    array.components = components.empty() ? 1 : std::stoi(components);
    const std::size_t a = vtp.find_first_not_of(" \n", vtp.find('>', tag) + 1);
    const std::size_t b = vtp.find('<', a);
    std::vector<unsigned char> bytes;
    unsigned buffer = 0;
    int bits = 0;
    bool valid = true;
    for (std::size_t k = a; k < b; ++k) {
      const char ch = vtp[k];
      if (ch == '=' || ch == ' ' || ch == '\n') continue;
      const int v = value(ch);
      if (v < 0) {
        valid = false;
        break;
      }
      buffer = (buffer << 6) | unsigned(v);
      bits += 6;
      if (bits >= 8) bits -= 8, bytes.push_back((buffer >> bits) & 0xff);
    }
    std::uint32_t header = 0;
    if (valid && bytes.size() >= 4) {
      for (int k = 3; k >= 0; --k) header = (header << 8) | bytes[k];
      array.complete = bytes.size() == 4 + header;
      array.bytes.assign(bytes.begin() + 4, bytes.end());
    }
    arrays.push_back(std::move(array));
  }
  return arrays;
}

// Starts `flumen args` in the background, waits until `file` exists (at most about two
// minutes), waits `delay` s more, sends `signal` and returns the exit status of flumen
// as the shell reports it (128 + signal when the signal ended it).
inline int run_then_signal(const std::string& args, const std::string& file, int signal,
                           double delay) {
  const std::string cmd = std::string("FLUMEN_PLUGIN_PATH= ") + FLUMEN_BINARY + " " + args +
                          " >/dev/null 2>&1 & pid=$!; n=0; while [ ! -e " + file +
                          " ] && kill -0 $pid 2>/dev/null && [ $n -lt 12000 ]; do sleep 0.01;" +
                          " n=$((n+1)); done; sleep " + std::to_string(delay) + "; kill -" +
                          std::to_string(signal) + " $pid; wait $pid";
  const int status = std::system(("sh -c '" + cmd + "'").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

}  // namespace flumen::test
