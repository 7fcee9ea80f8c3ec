// Schema validation: defaults, unknown keys, types, ranges, choices, with JSON paths.
#include <gtest/gtest.h>

#include "flumen/error.hpp"
#include "flumen/scene.hpp"

namespace flumen {
namespace {

const Schema& schema() {
  static const Schema s = {number("alpha", 0.1, "-", "viscosity", 0, 1),
                           integer("layers", 3, "layers", 1, 8),
                           choice("form", "seed", {"seed", "symmetric"}, "form"),
                           vector("g", {0, -9.81}, "m/s^2", "gravity")};
  return s;
}

std::string error_of(const char* text) {
  try {
    validate_parameters(schema(), nlohmann::json::parse(text), "s.json", "/viscosity",
                        "viscosity.artificial", 2);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Parameters, DefaultsFillMissingKeys) {
  const auto p = validate_parameters(schema(), nlohmann::json::parse(R"({"type": "x"})"), "s.json",
                                     "/v", "x", 2);
  EXPECT_DOUBLE_EQ(p.number("alpha"), 0.1);
  EXPECT_EQ(p.integer("layers"), 3);
  EXPECT_EQ(p.string("form"), "seed");
  EXPECT_EQ(p.vector("g").size(), 2u);
}

TEST(Parameters, OutOfRangeNamesPathRangeAndComponent) {
  EXPECT_EQ(error_of(R"({"alpha": 3.0})"),
            "s.json:/viscosity/alpha: 3.0 is outside [0, 1] (viscosity.artificial)");
}

TEST(Parameters, UnknownKeyListsAllowedKeys) {
  EXPECT_EQ(error_of(R"({"alpah": 0.1})"),
            "s.json:/viscosity/alpah: unknown key (viscosity.artificial); allowed keys: alpha, "
            "layers, form, g");
}

TEST(Parameters, WrongTypeSaysWhatWasExpected) {
  EXPECT_EQ(
      error_of(R"({"alpha": "big"})"),
      "s.json:/viscosity/alpha: \"big\" is a string, expected a number (viscosity.artificial)");
  EXPECT_EQ(
      error_of(R"({"layers": 2.5})"),
      "s.json:/viscosity/layers: 2.5 is a number, expected an integer (viscosity.artificial)");
  EXPECT_EQ(error_of(R"({"g": [1, 2, 3]})"),
            "s.json:/viscosity/g: [1,2,3] has 3 entries, expected 2 (viscosity.artificial)");
  EXPECT_EQ(
      error_of(R"({"form": "fancy"})"),
      "s.json:/viscosity/form: 'fancy' is not one of: seed, symmetric (viscosity.artificial)");
}

}  // namespace
}  // namespace flumen
