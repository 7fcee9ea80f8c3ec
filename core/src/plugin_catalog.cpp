// Plugin manifests, the search path, and Boost.DLL loading with ABI checks.
#include "flumen/plugin_catalog.hpp"

#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "flumen/error.hpp"

namespace flumen {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

ParameterType parse_type(const std::string& s, const std::string& where) {
  for (auto t : {ParameterType::number, ParameterType::integer, ParameterType::boolean,
                 ParameterType::string, ParameterType::choice, ParameterType::vector})
    if (s == to_string(t)) return t;
  throw InputError(where + ": unknown parameter type '" + s + "'");
}

json value_to_json(const ParameterValue& v) {
  return std::visit([](const auto& x) { return json(x); }, v);
}

ParameterValue value_from_json(const json& v, ParameterType t) {
  switch (t) {
    case ParameterType::number:
      return v.get<double>();
    case ParameterType::integer:
      return v.get<long>();
    case ParameterType::boolean:
      return v.get<bool>();
    case ParameterType::string:
    case ParameterType::choice:
      return v.get<std::string>();
    case ParameterType::vector:
      return v.get<std::vector<double>>();
  }
  return 0.0;
}

json limit_to_json(double x) {
  return std::isfinite(x) ? json(x) : json(nullptr);
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

}  // namespace

std::string default_plugin_dir() {
  // The core library lives in <prefix>/lib; plugins in <prefix>/lib/flumen/plugins.
  const auto core = boost::dll::this_line_location();
  return (core.parent_path() / "flumen" / "plugins").string();
}

std::vector<std::string> plugin_search_path(const std::vector<std::string>& extra) {
  std::vector<std::string> path = extra;
  if (const char* env = std::getenv("FLUMEN_PLUGIN_PATH")) {
    std::string s = env;
    std::size_t start = 0;
    while (start <= s.size()) {
      const auto end = s.find(':', start);
      const auto item = s.substr(start, end == std::string::npos ? std::string::npos : end - start);
      if (!item.empty()) path.push_back(item);
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  path.push_back(default_plugin_dir());
  return path;
}

PluginCatalog::PluginCatalog(const std::vector<std::string>& search_path) {
  std::set<std::string> seen_manifests;
  for (const auto& dir : search_path) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> manifests;
    for (const auto& f : fs::directory_iterator(dir, ec))
      if (f.path().string().ends_with(".manifest.json")) manifests.push_back(f.path());
    std::sort(manifests.begin(), manifests.end());
    for (const auto& m : manifests) {
      const std::string canonical = fs::weakly_canonical(m, ec).string();
      if (!seen_manifests.insert(canonical).second) continue;
      std::ifstream in(m);
      json j;
      try {
        j = json::parse(in);
      } catch (const json::exception& e) {
        throw InputError(m.string() + ": malformed plugin manifest: " + e.what());
      }
      try {
        const std::string library = (m.parent_path() / j.at("library").get<std::string>()).string();
        for (const auto& c : j.at("components")) {
          CatalogEntry e;
          e.library = library;
          e.manifest = m.string();
          e.info.name = c.at("name").get<std::string>();
          e.info.kind = c.at("kind").get<std::string>();
          e.info.summary = c.value("summary", "");
          e.info.reference = c.value("reference", "");
          e.info.equation = c.value("equation", "");
          for (const auto& p : c.at("parameters")) {
            ParameterSpec s;
            s.key = p.at("key").get<std::string>();
            s.type = parse_type(p.at("type").get<std::string>(), m.string());
            s.unit = p.value("unit", "");
            s.doc = p.value("doc", "");
            s.required = p.value("required", false);
            if (p.contains("default") && !p.at("default").is_null())
              s.default_value = value_from_json(p.at("default"), s.type);
            if (p.contains("min") && !p.at("min").is_null()) s.min = p.at("min").get<double>();
            if (p.contains("max") && !p.at("max").is_null()) s.max = p.at("max").get<double>();
            s.choices = p.value("choices", std::vector<std::string>{});
            s.vector_size = p.value("size", 0);
            e.info.schema.push_back(std::move(s));
          }
          if (c.contains("retired"))
            for (const auto& r : c.at("retired"))
              e.info.retired.push_back({r.at("key").get<std::string>(), r.value("value", ""),
                                        r.value("replacement", "")});
          if (const auto* other = find(e.info.name))
            throw InputError("component '" + e.info.name + "' is provided twice: by " +
                             other->library + " and by " + e.library);
          entries_.push_back(std::move(e));
        }
      } catch (const json::exception& e) {
        throw InputError(m.string() + ": malformed plugin manifest: " + e.what());
      }
    }
  }
}

const CatalogEntry* PluginCatalog::find(const std::string& name) const {
  for (const auto& e : entries_)
    if (e.info.name == name) return &e;
  return nullptr;
}

std::string PluginCatalog::unknown_message(const std::string& name, const std::string& kind) const {
  std::vector<std::string> known;
  std::string best;
  std::size_t best_d = 1000;
  for (const auto& e : entries_) {
    if (!kind.empty() && e.info.kind != kind) continue;
    known.push_back(e.info.name);
    const auto d = edit_distance(name, e.info.name);
    if (d < best_d) best_d = d, best = e.info.name;
  }
  std::string msg = "unknown component '" + name + "'; known " +
                    (kind.empty() ? std::string("") : kind + " ") + "components: ";
  if (known.empty()) {
    msg += "none (is the plugin path right? see `flumen plugins`)";
  } else {
    for (std::size_t k = 0; k < known.size(); ++k) msg += (k ? ", " : "") + known[k];
    if (best_d <= std::max<std::size_t>(3, name.size() / 3))
      msg += "; did you mean '" + best + "'?";
  }
  return msg;
}

std::shared_ptr<LoadedLibrary> load_plugin_library(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw InputError(path +
                     ": plugin library not found (named by its manifest; rebuild or reinstall it)");
  auto lib = std::make_shared<boost::dll::shared_library>();
  try {
    lib->load(path, boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
  } catch (const std::exception& e) {
    throw InputError(path + ": cannot load plugin library: " + e.what());
  }
  using InfoFn = const FlumenPluginInfo*();
  using RegisterFn = void(Registry&);
  if (!lib->has("flumen_plugin_info") || !lib->has("flumen_plugin_register"))
    throw InputError(path + ": not a flumen plugin (no flumen_plugin_info/flumen_plugin_register)");
  const FlumenPluginInfo* info = lib->get<InfoFn>("flumen_plugin_info")();
  if (info->abi != FLUMEN_PLUGIN_ABI)
    throw InputError(path + ": plugin ABI " + std::to_string(info->abi) +
                     " does not match the core's ABI " + std::to_string(FLUMEN_PLUGIN_ABI) +
                     "; rebuild the plugin against this flumen");
  if (std::strcmp(info->build_tag, FLUMEN_BUILD_TAG) != 0)
    throw InputError(path + ": plugin build tag '" + info->build_tag +
                     "' does not match the core's '" + FLUMEN_BUILD_TAG +
                     "'; rebuild the plugin with the same compiler and flumen");
  // A plugin library is never unloaded before the process ends: an exception, a
  // std::function or a static object it created may still point into its code when the
  // host reports an error (unloading it first turned such a report into SIGSEGV).
  static auto* resident = new std::vector<std::shared_ptr<boost::dll::shared_library>>;
  resident->push_back(lib);
  auto loaded = std::make_shared<LoadedLibrary>();
  loaded->handle = lib;
  loaded->path = path;
  lib->get<RegisterFn>("flumen_plugin_register")(loaded->registry);
  return loaded;
}

std::shared_ptr<LoadedLibrary> PluginCatalog::load(const CatalogEntry& entry) const {
  for (const auto& l : loaded_)
    if (l->path == entry.library) return l;
  auto l = load_plugin_library(entry.library);
  if (!l->registry.find(entry.info.name))
    throw InputError(entry.library + ": does not provide '" + entry.info.name + "' although " +
                     entry.manifest + " says so; regenerate the manifest");
  loaded_.push_back(l);
  return l;
}

std::vector<std::string> PluginCatalog::loaded_libraries() const {
  std::vector<std::string> v;
  for (const auto& l : loaded_) v.push_back(l->path);
  return v;
}

std::string manifest_json(const LoadedLibrary& library) {
  json j;
  j["flumen_manifest"] = 1;
  j["library"] = fs::path(library.path).filename().string();
  j["abi"] = FLUMEN_PLUGIN_ABI;
  j["build_tag"] = FLUMEN_BUILD_TAG;
  j["components"] = json::array();
  for (const auto& e : library.registry.entries()) {
    json c;
    c["name"] = e.info.name;
    c["kind"] = e.info.kind;
    c["summary"] = e.info.summary;
    c["reference"] = e.info.reference;
    c["equation"] = e.info.equation;
    c["parameters"] = json::array();
    for (const auto& s : e.info.schema) {
      json p;
      p["key"] = s.key;
      p["type"] = to_string(s.type);
      p["unit"] = s.unit;
      p["doc"] = s.doc;
      p["required"] = s.required;
      p["default"] = s.required ? json(nullptr) : value_to_json(s.default_value);
      p["min"] = limit_to_json(s.min);
      p["max"] = limit_to_json(s.max);
      if (!s.choices.empty()) p["choices"] = s.choices;
      if (s.type == ParameterType::vector) p["size"] = s.vector_size;
      c["parameters"].push_back(p);
    }
    if (!e.info.retired.empty()) {
      c["retired"] = json::array();
      for (const auto& r : e.info.retired)
        c["retired"].push_back(
            {{"key", r.key}, {"value", r.value}, {"replacement", r.replacement}});
    }
    j["components"].push_back(c);
  }
  return j.dump(2) + "\n";
}

}  // namespace flumen
