// Loading a scene file, applying --set overrides, and validating blocks against schemas.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "flumen/parameters.hpp"

namespace flumen {

// A parsed scene: the JSON after overrides, and where it came from (for messages).
struct Scene {
  std::string file;  // path as given by the user
  nlohmann::json root;
  int dimension = 2;
  std::string name;
};

// Reads and parses `path` (errors name file, line and column), applies overrides of
// the form "a.b.0.c=value" or "/a/b/0/c=value" (value parsed as JSON, else a string),
// and checks the top-level keys and the core sections.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});
// The same for the text of a scene file; `path` names it in messages and is the folder
// that relative file names in the scene are taken from.
Scene parse_scene(const std::string& text, const std::string& path,
                  const std::vector<std::string>& overrides = {});

// Validates a JSON object against a schema: unknown keys, types, ranges and choices.
// `path` is the JSON pointer of the block; `owner` names the component in messages.
// Keys in `ignored` (e.g. "type") are allowed and skipped.
Parameters validate_parameters(const Schema& schema, const nlohmann::json& block,
                               const std::string& file, const std::string& path,
                               const std::string& owner, int dimension,
                               const std::vector<std::string>& ignored = {"type"});

// The schemas of the core's own scene sections (documented in docs/scene-format.md).
const Schema& fluid_schema();
const Schema& discretisation_schema();
const Schema& domain_schema();
const Schema& fluid_box_schema();
const Schema& wall_box_schema();
const Schema& wall_block_schema();
const Schema& fluid_polygon_schema();
const Schema& wall_polyline_schema();
const Schema& fluid_mesh_schema();
const Schema& wall_mesh_schema();
const Schema& output_schema();
const Schema& run_schema();

// "file:/json/pointer: message" — the one format of every scene error.
std::string scene_error(const std::string& file, const std::string& path,
                        const std::string& message);

}  // namespace flumen
