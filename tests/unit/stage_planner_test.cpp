// The stage planner on fake stages: order by declared fields, conflicts and cycles.
#include <gtest/gtest.h>

#include "flumen/error.hpp"
#include "stage_planner.hpp"

namespace flumen {
namespace {

StageDeclaration stage(std::string name, Phase phase, std::vector<std::string> reads,
                       std::vector<std::string> writes, std::vector<std::string> accumulates = {}) {
  std::string component = "test." + name;
  return {std::move(name),  std::move(component), phase,
          std::move(reads), std::move(writes),    std::move(accumulates)};
}

bool any_field(const std::string&) {
  return true;
}

std::vector<std::string> names(const std::vector<StageDeclaration>& stages) {
  std::vector<std::string> v;
  for (std::size_t k : plan_stage_order(stages, any_field)) v.push_back(stages[k].name);
  return v;
}

std::string error_of(const std::vector<StageDeclaration>& stages) {
  try {
    plan_stage_order(stages, any_field);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(StagePlanner, WritersThenAccumulatorsThenReadersWhateverTheDeclarationOrder) {
  // Given a reader, an accumulator and a writer of one field declared in reverse order,
  // and an updater (reads and writes), the order is writer, accumulator and updater (in
  // declaration order), reader.
  const std::vector<StageDeclaration> s = {
      stage("reader", Phase::rates, {"a"}, {}),
      stage("accumulator", Phase::rates, {}, {}, {"a"}),
      stage("updater", Phase::rates, {"a"}, {"a"}),
      stage("writer", Phase::rates, {}, {"a"}),
  };
  EXPECT_EQ(names(s), (std::vector<std::string>{"writer", "accumulator", "updater", "reader"}));
}

TEST(StagePlanner, PhasesInTheirFixedOrderAndIndependentStagesAsDeclared) {
  const std::vector<StageDeclaration> s = {
      stage("observe", Phase::observe, {"a"}, {}),
      stage("second", Phase::rates, {"b"}, {"c"}),
      stage("motion", Phase::boundary_motion, {}, {"position@wall"}),
      stage("first", Phase::rates, {"d"}, {"e"}),
      stage("state", Phase::state, {"density"}, {"pressure"}),
  };
  EXPECT_EQ(names(s), (std::vector<std::string>{"motion", "state", "second", "first", "observe"}));
}

TEST(StagePlanner, ChainsAcrossFieldsAreFollowed) {
  // c reads y, written by b, which reads x, written by a: a, b, c.
  const std::vector<StageDeclaration> s = {
      stage("c", Phase::state, {"y"}, {"z"}),
      stage("b", Phase::state, {"x"}, {"y"}),
      stage("a", Phase::state, {}, {"x"}),
  };
  EXPECT_EQ(names(s), (std::vector<std::string>{"a", "b", "c"}));
}

TEST(StagePlanner, TwoPlainWritersOfOneFieldInAPhaseAreRefusedNamingBoth) {
  const std::vector<StageDeclaration> s = {
      stage("one", Phase::state, {}, {"pressure"}),
      stage("two", Phase::state, {}, {"pressure"}),
  };
  EXPECT_EQ(error_of(s),
            "field 'pressure' is written in phase state by both test.one (one) and test.two (two)");
  // In different phases they do not conflict.
  auto apart = s;
  apart[1].phase = Phase::post_step;
  EXPECT_EQ(error_of(apart), "");
}

TEST(StagePlanner, KindQualifiedFieldsOverlapOnlyTheirKindAndTheWholeField) {
  EXPECT_TRUE(fields_overlap("pressure", "pressure@wall"));
  EXPECT_TRUE(fields_overlap("pressure@wall", "pressure@wall"));
  EXPECT_FALSE(fields_overlap("pressure@fluid", "pressure@wall"));
  EXPECT_FALSE(fields_overlap("pressure", "pressure_n"));
  // Writers of the fluid and the wall part of one field share a phase...
  EXPECT_EQ(error_of({stage("fluid", Phase::state, {}, {"pressure@fluid"}),
                      stage("wall", Phase::state, {}, {"pressure@wall"})}),
            "");
  // ...but a writer of the whole field conflicts with a writer of a part.
  EXPECT_NE(error_of({stage("all", Phase::state, {}, {"pressure"}),
                      stage("wall", Phase::state, {}, {"pressure@wall"})}),
            "");
  // A wall-only update (reads and writes pressure@wall) runs after the whole writer,
  // and a reader of the fluid part does not wait for it.
  EXPECT_EQ(names({stage("reader", Phase::state, {"pressure@fluid"}, {}),
                   stage("update", Phase::state, {"pressure@wall"}, {"pressure@wall"}),
                   stage("eos", Phase::state, {}, {"pressure"})}),
            (std::vector<std::string>{"eos", "reader", "update"}));
}

TEST(StagePlanner, ACycleIsRefusedNamingItsStages) {
  const std::vector<StageDeclaration> s = {
      stage("free", Phase::rates, {"q"}, {"r"}),
      stage("a", Phase::rates, {"y"}, {"x"}),
      stage("b", Phase::rates, {"x"}, {"y"}),
  };
  EXPECT_EQ(error_of(s),
            "stages of phase rates depend on each other in a cycle: test.a (a), test.b (b)");
}

TEST(StagePlanner, AFieldNoComponentProvidesIsRefused) {
  const std::vector<StageDeclaration> s = {stage("needs", Phase::rates, {"shifting@fluid"}, {})};
  try {
    plan_stage_order(s, [](const std::string& f) { return f != "shifting"; });
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "stage 'needs' of test.needs reads field 'shifting@fluid' that no named "
                 "component provides");
  }
}

}  // namespace
}  // namespace flumen
