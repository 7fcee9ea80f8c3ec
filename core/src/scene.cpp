// Scene loading and schema validation; every error names file and JSON path.
#include "flumen/scene.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "flumen/error.hpp"

namespace flumen {
namespace {

using nlohmann::json;

const std::vector<std::string> kTopLevelKeys = {
    "name",   "description", "dimension",  "fluid",      "discretisation", "domain", "geometry",
    "kernel", "eos",         "integrator", "components", "probes",         "output", "run"};

std::string join(const std::vector<std::string>& items, const std::string& sep) {
  std::string s;
  for (std::size_t k = 0; k < items.size(); ++k) s += (k ? sep : "") + items[k];
  return s;
}

std::string short_json(const json& v) {
  std::string s = v.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

std::string type_name(const json& v) {
  if (v.is_number()) return "a number";
  if (v.is_boolean()) return "a boolean";
  if (v.is_string()) return "a string";
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  return "null";
}

std::string range_text(const ParameterSpec& s) {
  std::ostringstream os;
  os.precision(12);
  os << "[" << s.min << ", " << s.max << "]";
  return os.str();
}

// Line and column of a byte offset in text (1-based).
std::pair<std::size_t, std::size_t> line_column(const std::string& text, std::size_t byte) {
  std::size_t line = 1, col = 1;
  for (std::size_t k = 0; k < byte && k < text.size(); ++k) {
    if (text[k] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

json parse_override_value(const std::string& text) {
  try {
    return json::parse(text);
  } catch (const json::parse_error&) {
    return json(text);
  }
}

void apply_override(json& root, const std::string& file, const std::string& item) {
  const auto eq = item.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set '" + item +
                     "': expected path=value, e.g. discretisation.spacing=0.002");
  std::string path = item.substr(0, eq);
  if (path[0] != '/') {
    std::string p = "/";
    for (char c : path) p += (c == '.') ? '/' : c;
    path = p;
  }
  json::json_pointer ptr;
  try {
    ptr = json::json_pointer(path);
  } catch (const json::exception&) {
    throw InputError("--set '" + item + "': '" + path + "' is not a valid path");
  }
  // "list.-=value" appends to a list (JSON pointer's "-": past the last element); the
  // list is created when its parent object has none yet.
  if (!ptr.empty() && ptr.back() == "-") {
    auto parent = ptr.parent_pointer();
    if (!parent.empty() && !root.contains(parent) && root.contains(parent.parent_pointer()) &&
        root.at(parent.parent_pointer()).is_object())
      root[parent] = json::array();
    if (!root.contains(parent) || !root.at(parent).is_array())
      throw InputError(scene_error(file, parent.to_string(),
                                   "--set: '-' appends to a list, and "
                                   "there is no list here"));
    root.at(parent).push_back(parse_override_value(item.substr(eq + 1)));
    return;
  }
  // The parent must exist; the key itself may be new (it is validated later).
  if (!ptr.empty()) {
    auto parent = ptr.parent_pointer();
    if (!root.contains(parent))
      throw InputError(scene_error(file, parent.to_string(), "--set: no such object in the scene"));
    if (root.at(parent).is_array()) {
      const std::string last = ptr.back();
      const bool index = !last.empty() && last.find_first_not_of("0123456789") == std::string::npos;
      if (!index || std::stoul(last) >= root.at(parent).size())
        throw InputError(scene_error(file, path, "--set: no such array element"));
    }
  }
  root[ptr] = parse_override_value(item.substr(eq + 1));
}

}  // namespace

std::string scene_error(const std::string& file, const std::string& path,
                        const std::string& message) {
  return file + ":" + (path.empty() ? "/" : path) + ": " + message;
}

Parameters validate_parameters(const Schema& schema, const json& block, const std::string& file,
                               const std::string& path, const std::string& owner, int dimension,
                               const std::vector<std::string>& ignored) {
  const std::string who = owner.empty() ? "" : " (" + owner + ")";
  if (!block.is_object())
    throw InputError(
        scene_error(file, path, "expected an object, found " + type_name(block) + who));
  std::vector<std::string> keys;
  for (const auto& s : schema) keys.push_back(s.key);
  for (auto it = block.begin(); it != block.end(); ++it) {
    if (std::find(ignored.begin(), ignored.end(), it.key()) != ignored.end()) continue;
    if (std::find(keys.begin(), keys.end(), it.key()) == keys.end())
      throw InputError(scene_error(file, path + "/" + it.key(),
                                   "unknown key" + who + "; allowed keys: " +
                                       (keys.empty() ? std::string("none") : join(keys, ", "))));
  }
  std::map<std::string, ParameterValue> values;
  for (const auto& s : schema) {
    const std::string p = path + "/" + s.key;
    if (!block.contains(s.key)) {
      if (s.required)
        throw InputError(scene_error(
            file, p, "missing required " + std::string(to_string(s.type)) + who + ": " + s.doc));
      values[s.key] = s.default_value;
      continue;
    }
    const json& v = block.at(s.key);
    auto wrong = [&](const std::string& expected) {
      return InputError(scene_error(
          file, p, short_json(v) + " is " + type_name(v) + ", expected " + expected + who));
    };
    auto check_range = [&](double x) {
      if (!std::isfinite(x) || x < s.min || x > s.max)
        throw InputError(scene_error(file, p,
                                     short_json(v) + " is outside " + range_text(s) +
                                         (s.unit.empty() || s.unit == "-" ? "" : " " + s.unit) +
                                         who));
    };
    switch (s.type) {
      case ParameterType::number:
        if (!v.is_number()) throw wrong("a number");
        check_range(v.get<double>());
        values[s.key] = v.get<double>();
        break;
      case ParameterType::integer:
        if (!v.is_number_integer()) throw wrong("an integer");
        check_range(static_cast<double>(v.get<long>()));
        values[s.key] = v.get<long>();
        break;
      case ParameterType::boolean:
        if (!v.is_boolean()) throw wrong("a boolean");
        values[s.key] = v.get<bool>();
        break;
      case ParameterType::string:
        if (!v.is_string()) throw wrong("a string");
        values[s.key] = v.get<std::string>();
        break;
      case ParameterType::choice: {
        if (!v.is_string()) throw wrong("one of " + join(s.choices, ", "));
        const auto c = v.get<std::string>();
        if (std::find(s.choices.begin(), s.choices.end(), c) == s.choices.end())
          throw InputError(
              scene_error(file, p, "'" + c + "' is not one of: " + join(s.choices, ", ") + who));
        values[s.key] = c;
        break;
      }
      case ParameterType::vector: {
        if (s.vector_size == kRotationSize) {
          // A number in 2D (the rotation about z), 3 numbers in 3D.
          if (dimension == 2) {
            if (!v.is_number())
              throw InputError(scene_error(
                  file, p,
                  short_json(v) + ": in 2D this is one number (about z), e.g. " + "-0.2" + who));
            check_range(v.get<double>());
            values[s.key] = std::vector<double>{v.get<double>()};
            break;
          }
        }
        const int n = s.vector_size == kRotationSize ? 3
                      : s.vector_size < 0            ? dimension
                                                     : s.vector_size;
        const std::string expected =
            n > 0 ? "an array of " + std::to_string(n) + " numbers" : "an array of numbers";
        if (!v.is_array()) throw wrong(expected);
        if (n > 0 && static_cast<int>(v.size()) != n)
          throw InputError(scene_error(file, p,
                                       short_json(v) + " has " + std::to_string(v.size()) +
                                           " entries, expected " + std::to_string(n) + who));
        std::vector<double> x;
        for (const auto& e : v) {
          if (!e.is_number()) throw wrong(expected);
          check_range(e.get<double>());
          x.push_back(e.get<double>());
        }
        values[s.key] = x;
        break;
      }
    }
  }
  return Parameters(std::move(values));
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open scene file (does it exist?)");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_scene(buffer.str(), path, overrides);
}

Scene parse_scene(const std::string& text, const std::string& path,
                  const std::vector<std::string>& overrides) {
  Scene scene;
  scene.file = path;
  try {
    scene.root = json::parse(text);
  } catch (const json::parse_error& e) {
    const std::size_t byte = e.byte > 0 ? e.byte - 1 : 0;
    const auto [line, col] = line_column(text, byte);
    std::string what = e.what();
    if (auto k = what.find("parse error"); k != std::string::npos) what = what.substr(k);
    throw InputError(path + ":" + std::to_string(line) + ":" + std::to_string(col) +
                     ": malformed JSON: " + what);
  } catch (const json::exception& e) {
    // Valid syntax the parser cannot hold, e.g. a number beyond the range of a double
    // (1e999; found by fuzz/scene_fuzzer, tests/data/fuzz/scene/number_overflow.json).
    std::string what = e.what();
    if (auto k = what.find("] "); k != std::string::npos) what = what.substr(k + 2);
    throw InputError(path + ": malformed JSON: " + what);
  }
  if (!scene.root.is_object())
    throw InputError(scene_error(path, "", "the scene must be a JSON object"));
  for (const auto& o : overrides) apply_override(scene.root, path, o);

  const json& r = scene.root;
  for (auto it = r.begin(); it != r.end(); ++it)
    if (std::find(kTopLevelKeys.begin(), kTopLevelKeys.end(), it.key()) == kTopLevelKeys.end())
      throw InputError(
          scene_error(path, "/" + it.key(),
                      "unknown key; allowed top-level keys: " + join(kTopLevelKeys, ", ")));
  for (const char* key :
       {"dimension", "discretisation", "domain", "geometry", "kernel", "eos", "integrator", "run"})
    if (!r.contains(key))
      throw InputError(scene_error(path, std::string("/") + key, "missing required key"));
  const json& d = r.at("dimension");
  if (!d.is_number_integer() || (d.get<int>() != 2 && d.get<int>() != 3))
    throw InputError(scene_error(path, "/dimension", short_json(d) + " is not 2 or 3"));
  scene.dimension = d.get<int>();
  if (r.contains("name")) {
    if (!r.at("name").is_string())
      throw InputError(scene_error(
          path, "/name",
          short_json(r.at("name")) + " is " + type_name(r.at("name")) + ", expected a string"));
    scene.name = r.at("name").get<std::string>();
  } else {
    auto slash = path.find_last_of('/');
    scene.name = path.substr(slash == std::string::npos ? 0 : slash + 1);
    if (auto dot = scene.name.rfind(".json"); dot != std::string::npos) scene.name.resize(dot);
  }
  for (const char* key : {"geometry", "components", "probes"})
    if (r.contains(key) && !r.at(key).is_array())
      throw InputError(scene_error(path, std::string("/") + key,
                                   "is " + type_name(r.at(key)) + ", expected an array"));
  return scene;
}

}  // namespace flumen
