// Problem files: every built-in problem parses; the time grid resolves from
// any two of h, duration and knots; bad input gives one-line errors naming the
// file and the field; a spec survives a round trip through its JSON.
#include "ceres_gait/transcription/problem_spec.h"

#include <cmath>
#include <string>

#include "ceres_gait/transcription/builtin_problems.h"
#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

const char kMinimal[] = R"({
  "name": "drop",
  "model": {"name": "hopper1d"},
  "time": {"h": 0.1, "duration": 1.0}
})";

std::string ErrorOf(const std::string& text) {
  ProblemSpec spec;
  std::string error;
  EXPECT_FALSE(ParseProblemSpec(text, "file.json", &spec, &error));
  EXPECT_EQ(error.find('\n'), std::string::npos) << "one line: " << error;
  EXPECT_EQ(error.rfind("file.json: ", 0), 0u) << error;
  return error;
}

TEST(ProblemSpec, EveryBuiltinProblemParses) {
  ASSERT_FALSE(BuiltinProblems().empty());
  for (const BuiltinProblem& problem : BuiltinProblems()) {
    ProblemSpec spec;
    std::string error;
    EXPECT_TRUE(LoadProblem(problem.name, &spec, &error)) << error;
    EXPECT_EQ(spec.name, problem.name);
  }
}

TEST(ProblemSpec, PassiveHopperSettings) {
  ProblemSpec spec;
  std::string error;
  ASSERT_TRUE(LoadProblem("hopper_passive", &spec, &error)) << error;
  EXPECT_EQ(spec.model, "hopper1d");
  EXPECT_EQ(spec.knots, 61);
  EXPECT_DOUBLE_EQ(spec.h, 0.1);
  EXPECT_DOUBLE_EQ(spec.duration, 6.0);
  EXPECT_DOUBLE_EQ(spec.initial_q.at("y"), 1.3);
  EXPECT_DOUBLE_EQ(spec.model_parameters.at("zeta_l"), 0.0);
  EXPECT_EQ(spec.locked_coordinates, std::vector<std::string>{"u_l"});
  EXPECT_LE(spec.homotopy.final_relaxation, 1e-8);
}

TEST(ProblemSpec, TimeGridFromAnyTwo) {
  ProblemSpec spec;
  std::string error;
  ASSERT_TRUE(ParseProblemSpec(kMinimal, "m", &spec, &error)) << error;
  EXPECT_EQ(spec.knots, 11);
  const std::string knots_duration = R"({"name": "a",
    "model": {"name": "hopper1d"}, "time": {"knots": 5, "duration": 2.0}})";
  ASSERT_TRUE(ParseProblemSpec(knots_duration, "m", &spec, &error)) << error;
  EXPECT_DOUBLE_EQ(spec.h, 0.5);
  const std::string knots_h = R"({"name": "a",
    "model": {"name": "hopper1d"}, "time": {"knots": 5, "h": 0.25}})";
  ASSERT_TRUE(ParseProblemSpec(knots_h, "m", &spec, &error)) << error;
  EXPECT_DOUBLE_EQ(spec.duration, 1.0);
}

TEST(ProblemSpec, SetTimeStepKeepsTheDuration) {
  ProblemSpec spec;
  std::string error;
  ASSERT_TRUE(ParseProblemSpec(kMinimal, "m", &spec, &error)) << error;
  ASSERT_TRUE(SetTimeStep(0.25, &spec, &error)) << error;
  EXPECT_EQ(spec.knots, 5);
  EXPECT_DOUBLE_EQ(spec.duration, 1.0);
  EXPECT_FALSE(SetTimeStep(0.3, &spec, &error));
  EXPECT_NE(error.find("does not divide"), std::string::npos) << error;
  EXPECT_FALSE(SetTimeStep(-0.1, &spec, &error));
  EXPECT_EQ(spec.h, 0.25);  // unchanged after a failure
}

TEST(ProblemSpec, BadInputNamesTheField) {
  EXPECT_NE(ErrorOf("{").find("JSON"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({"model": {"name": "hopper1d"}})").find("name"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"name": "a", "model": {"name": "robot"},
                        "time": {"h": 1, "knots": 3}})")
                .find("model.name"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"name": "a", "model": {"name": "hopper1d",
                        "parameters": {"m3": -1}}, "time": {"h": 1, "knots": 3}})")
                .find("m3"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"name": "a", "model": {"name": "hopper1d",
                        "parameters": {"mass": 1}}, "time": {"h": 1, "knots": 3}})")
                .find("model.parameters.mass"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"name": "a", "model": {"name": "hopper1d"},
                        "time": {"h": -1, "knots": 3}})")
                .find("time.h"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"name": "a", "model": {"name": "hopper1d"},
                        "time": {"h": 0.3, "duration": 1.0}})")
                .find("whole number"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"name": "a", "model": {"name": "hopper1d"},
                        "time": {"h": 0.1, "duration": 1.0, "knots": 4}})")
                .find("inconsistent"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"name": "a", "model": {"name": "hopper1d"},
                        "time": {"h": 0.1, "knots": 4}, "scheme": "rk4"})")
                .find("scheme"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"name": "a", "model": {"name": "hopper1d"},
                        "time": {"h": 0.1, "knots": 4}, "speed": 1})")
                .find("speed"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"name": "a", "model": {"name": "hopper1d"},
                        "time": {"h": 0.1, "knots": 4},
                        "initial_state": {"q": {"x": 1}}})")
                .find("initial_state.q.x"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"name": "a", "model": {"name": "hopper1d"},
                        "time": {"h": 0.1, "knots": 4},
                        "locked_coordinates": ["u_l"]})")
                .find("locked_coordinates"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"name": "a", "model": {"name": "hopper1d"},
                        "time": {"h": 0.1, "knots": 4},
                        "homotopy": {"relaxation_reduction": 2}})")
                .find("relaxation_reduction"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"name": "a", "model": {"name": "hopper1d"},
                        "time": {"h": 0.1, "knots": 4},
                        "homotopy": {"final_relaxation": "small"}})")
                .find("homotopy.final_relaxation"),
            std::string::npos);
}

// The gait fields: each wrong value names its field.
TEST(ProblemSpec, BadGaitInputNamesTheField) {
  const std::string biped = R"("name": "a", "model": {"name": "planar_biped"},
                               "time": {"h": 0.03, "knots": 40})";
  const auto error_of = [&biped](const std::string& fields) {
    return ErrorOf("{" + biped + ", " + fields + "}");
  };
  EXPECT_NE(
      error_of(R"("half_stride": {"speed": -0.3})").find("half_stride.speed"),
      std::string::npos);
  EXPECT_NE(error_of(R"("half_stride": {})").find("half_stride.speed"),
            std::string::npos);
  EXPECT_NE(error_of(R"("half_stride": {"speed": 0.3}, "periodic": true)")
                .find("half_stride"),
            std::string::npos);
  EXPECT_NE(error_of(R"("cost": "cost_of_transport")").find("cost"),
            std::string::npos);
  EXPECT_NE(error_of(R"("coordinate_limits": {"u_lL": [0.15, -0.15]})")
                .find("coordinate_limits.u_lL"),
            std::string::npos);
  EXPECT_NE(error_of(R"("coordinate_limits": {"wing": [0, 1]})")
                .find("coordinate_limits.wing"),
            std::string::npos);
  EXPECT_NE(error_of(R"("coordinate_limits": {"u_lL": 0.15})")
                .find("coordinate_limits.u_lL"),
            std::string::npos);
  EXPECT_NE(error_of(R"("contact": {"no_slip_floor": -1})")
                .find("contact.no_slip_floor"),
            std::string::npos);
  EXPECT_NE(error_of(R"("initial_guess": {"kind": "walking"})")
                .find("initial_guess.kind"),
            std::string::npos);
  EXPECT_NE(error_of(R"("restarts": 0)").find("restarts"), std::string::npos);
  EXPECT_NE(error_of(R"("scheme_continuation": "sometimes")")
                .find("scheme_continuation"),
            std::string::npos);
  EXPECT_NE(error_of(R"("continuation_relaxation": -1)")
                .find("continuation_relaxation"),
            std::string::npos);
  EXPECT_NE(error_of(R"("homotopy": {"sparse_linear_algebra": "dense"})")
                .find("sparse_linear_algebra"),
            std::string::npos);
  // A model without a mirror has no half stride and no leg swing.
  EXPECT_NE(ErrorOf(R"({"name": "a", "model": {"name": "hopper1d"},
                        "time": {"h": 0.1, "knots": 4},
                        "half_stride": {"speed": 1}})")
                .find("half_stride"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"name": "a", "model": {"name": "hopper1d"},
                        "time": {"h": 0.1, "knots": 4},
                        "initial_guess": {"kind": "legs_crossing"}})")
                .find("initial_guess.kind"),
            std::string::npos);
}

// The quadruped's names are those of its catalogue entry; it declares its
// left/right mirror, so that a half stride is read, while a model without one
// (the hopper) is refused with a message naming it.
TEST(ProblemSpec, QuadrupedHalfStrideAndNoMirrorRefused) {
  const std::string quadruped =
      R"("name": "a", "model": {"name": "planar_quadruped"},
         "time": {"h": 0.03, "knots": 30})";
  ProblemSpec spec;
  std::string error;
  EXPECT_TRUE(ParseProblemSpec("{" + quadruped + R"(, "periodic": true,
      "coordinate_limits": {"u_alphaFR": [-0.78, 0.78], "u_lHL": [-0.15, 0.15]},
      "initial_guess": {"kind": "legs_crossing"}})",
                               "file.json",
                               &spec,
                               &error))
      << error;
  EXPECT_EQ(spec.model, "planar_quadruped");
  EXPECT_FALSE(spec.full_stride);
  ASSERT_TRUE(
      ParseProblemSpec("{" + quadruped + R"(, "half_stride": {"speed": 0.5}})",
                       "file.json",
                       &spec,
                       &error))
      << error;
  EXPECT_TRUE(spec.half_stride);
  EXPECT_EQ(spec.speed, 0.5);
  const std::string hopper = ErrorOf(
      R"({"name": "a", "model": {"name": "hopper1d"},
          "time": {"h": 0.03, "knots": 30}, "half_stride": {"speed": 0.5}})");
  EXPECT_NE(hopper.find("half_stride"), std::string::npos) << hopper;
  EXPECT_NE(hopper.find("hopper1d has no left/right mirror"), std::string::npos)
      << hopper;
}

// The swing pairing of the generic guesses: a four-legged model takes
// lateral, diagonal or fore_aft; a two-legged one only lateral; it survives
// a round trip.
TEST(ProblemSpec, SwingPairingNeedsFourLegs) {
  const std::string quadruped =
      R"({"name": "a", "model": {"name": "planar_quadruped"},
          "time": {"h": 0.03, "knots": 30}, "half_stride": {"speed": 0.5},
          "initial_guess": {"kind": "legs_crossing", "swing_pairing": ")";
  ProblemSpec spec;
  std::string error;
  ASSERT_TRUE(ParseProblemSpec(
      quadruped + R"(diagonal"}})", "file.json", &spec, &error))
      << error;
  EXPECT_EQ(spec.swing_pairing, "diagonal");
  ProblemSpec again;
  ASSERT_TRUE(
      ParseProblemSpec(ProblemSpecToJson(spec), "again", &again, &error))
      << error;
  EXPECT_EQ(again.swing_pairing, "diagonal");
  const std::string unknown = ErrorOf(quadruped + R"(sideways"}})");
  EXPECT_NE(unknown.find("initial_guess.swing_pairing"), std::string::npos)
      << unknown;
  EXPECT_NE(unknown.find("'sideways'"), std::string::npos) << unknown;
  const std::string biped = ErrorOf(
      R"({"name": "a", "model": {"name": "planar_biped"},
          "time": {"h": 0.03, "knots": 30}, "half_stride": {"speed": 0.5},
          "initial_guess": {"kind": "legs_crossing",
                            "swing_pairing": "fore_aft"}})");
  EXPECT_NE(biped.find("needs a model with four legs"), std::string::npos)
      << biped;
}

// A full stride at an average speed: any model, no mirror, a distance for the
// cost of transport; it survives a round trip.
TEST(ProblemSpec, FullStride) {
  const std::string quadruped =
      R"("name": "a", "model": {"name": "planar_quadruped"},
         "time": {"h": 0.03, "knots": 30})";
  ProblemSpec spec;
  std::string error;
  ASSERT_TRUE(ParseProblemSpec("{" + quadruped + R"(,
      "full_stride": {"speed": 0.5}, "cost": "cost_of_transport"})",
                               "file.json",
                               &spec,
                               &error))
      << error;
  EXPECT_TRUE(spec.full_stride);
  EXPECT_FALSE(spec.half_stride);
  EXPECT_FALSE(spec.periodic);
  EXPECT_EQ(spec.speed, 0.5);
  ProblemSpec again;
  ASSERT_TRUE(
      ParseProblemSpec(ProblemSpecToJson(spec), "again", &again, &error))
      << error;
  EXPECT_TRUE(again.full_stride);
  EXPECT_EQ(again.speed, 0.5);
  EXPECT_EQ(again.cost, "cost_of_transport");

  const auto error_of = [&quadruped](const std::string& fields) {
    return ErrorOf("{" + quadruped + ", " + fields + "}");
  };
  EXPECT_NE(
      error_of(R"("full_stride": {"speed": 0})").find("full_stride.speed"),
      std::string::npos);
  EXPECT_NE(error_of(R"("full_stride": {})").find("full_stride.speed"),
            std::string::npos);
  EXPECT_NE(error_of(R"("full_stride": {"speed": 0.5, "mirror": true})")
                .find("full_stride"),
            std::string::npos);
  EXPECT_NE(error_of(R"("full_stride": {"speed": 0.5}, "periodic": true)")
                .find("excludes \"periodic\""),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"name": "a", "model": {"name": "planar_biped"},
                        "time": {"h": 0.03, "knots": 30},
                        "half_stride": {"speed": 0.3},
                        "full_stride": {"speed": 0.3}})")
                .find("excludes half_stride"),
            std::string::npos);
  EXPECT_NE(error_of(R"("cost": "cost_of_transport")")
                .find("needs half_stride or full_stride"),
            std::string::npos);
}

TEST(ProblemSpec, BipedRoundTripKeepsTheGaitFields) {
  ProblemSpec spec;
  std::string error;
  ASSERT_TRUE(LoadProblem("biped", &spec, &error)) << error;
  EXPECT_TRUE(spec.half_stride);
  EXPECT_EQ(spec.cost, "cost_of_transport");
  ASSERT_EQ(spec.coordinate_limits.size(), 4u);
  EXPECT_NEAR(
      spec.coordinate_limits.at("u_alphaL").second, std::atan(1.0), 1e-15);
  ProblemSpec again;
  ASSERT_TRUE(
      ParseProblemSpec(ProblemSpecToJson(spec), "round trip", &again, &error))
      << error;
  EXPECT_EQ(again.half_stride, spec.half_stride);
  EXPECT_EQ(again.speed, spec.speed);
  EXPECT_EQ(again.coordinate_limits, spec.coordinate_limits);
  EXPECT_EQ(again.no_slip_floor, spec.no_slip_floor);
  EXPECT_EQ(again.initial_guess, spec.initial_guess);
  EXPECT_EQ(again.swing_amplitude, spec.swing_amplitude);
  EXPECT_EQ(again.restarts, spec.restarts);
  EXPECT_TRUE(spec.scheme_continuation);
  EXPECT_TRUE(spec.continuation_only);
  EXPECT_EQ(again.scheme_continuation, spec.scheme_continuation);
  EXPECT_EQ(again.continuation_only, spec.continuation_only);
  EXPECT_EQ(again.continuation_relaxation, spec.continuation_relaxation);
  EXPECT_EQ(again.homotopy.sparse_linear_algebra,
            spec.homotopy.sparse_linear_algebra);
}

TEST(ProblemSpec, RoundTripThroughJson) {
  ProblemSpec spec;
  std::string error;
  ASSERT_TRUE(LoadProblem("hopper_passive", &spec, &error)) << error;
  ProblemSpec again;
  ASSERT_TRUE(
      ParseProblemSpec(ProblemSpecToJson(spec), "round trip", &again, &error))
      << error;
  EXPECT_EQ(again.name, spec.name);
  EXPECT_EQ(again.scheme, spec.scheme);
  EXPECT_EQ(again.knots, spec.knots);
  EXPECT_EQ(again.h, spec.h);
  EXPECT_EQ(again.initial_q, spec.initial_q);
  EXPECT_EQ(again.initial_qd, spec.initial_qd);
  EXPECT_EQ(again.locked_coordinates, spec.locked_coordinates);
  EXPECT_EQ(again.homotopy.final_relaxation, spec.homotopy.final_relaxation);
  // Every parameter is written out explicitly; the values agree.
  for (const auto& [name, value] : spec.model_parameters) {
    EXPECT_EQ(again.model_parameters.at(name), value) << name;
  }
}

// A YAML file may hold bytes that are not UTF-8 in a string (found by
// fuzzing: the description); the spec's JSON (what every result.json
// carries) replaces them instead of throwing, and parses again.
TEST(ProblemSpec, AStringThatIsNotUtf8IsWrittenReplaced) {
  ProblemSpec spec;
  std::string error;
  ASSERT_TRUE(LoadProblem("hopper_passive", &spec, &error)) << error;
  spec.description = "bad byte \x8e here";
  std::string text;
  ASSERT_NO_THROW(text = ProblemSpecToJson(spec));
  EXPECT_NE(text.find("bad byte \xEF\xBF\xBD here"), std::string::npos) << text;
  ProblemSpec again;
  EXPECT_TRUE(ParseProblemSpec(text, "round trip", &again, &error)) << error;
}

}  // namespace
}  // namespace ceres_gait
