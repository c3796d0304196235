// SPDX-License-Identifier: Apache-2.0
// rec::Recording (include/hympo/io/recording.hpp): the JSON it writes holds the scene, the poses
// frame by frame and the channels step by step in the documented layout, names are escaped,
// and a pose list, a channel or a shape's body that does not fit the scene is refused naming it.
// (viewer/test/format.test.mjs parses a recording that a program wrote.)
#include <catch2/catch.hpp>

#include <hympo/io/recording.hpp>

#include <string>
#include <vector>

using namespace hympo;
using Catch::Matchers::Contains;

namespace {
rec::Recording two_bodies() {
  rec::Scene s;
  s.name = "two \"quoted\" bodies";
  s.bodies = {"a", "b"};
  rec::Shape box;
  box.body = 0;
  rec::Shape ball;
  ball.type = "sphere";
  ball.size = {0.05, 0, 0};
  ball.body = 1;
  s.shapes = {box, ball};
  rec::Channels ch;
  ch.continuous = {"push"};
  ch.categorical = {{"gear", {"low", "high"}}};
  return rec::Recording(s, ch, 0.1);
}
}  // namespace

TEST_CASE("A recording's JSON holds the scene, the poses per frame and the channels per step", "[recording]") {
  rec::Recording r = two_bodies();
  r.begin_episode();
  std::vector<rec::Pose> p(2);
  r.frame(p);
  p[1].pos = {0.5, 0, 0};
  const double push[1] = {0.25};
  const int gear[1] = {1};
  r.step(-1.5, push, gear);
  r.frame(p);
  const std::string j = r.json();
  CHECK_THAT(j, Contains("\"format\": \"hympo-recording\", \"version\": 1"));
  CHECK_THAT(j, Contains("\"name\": \"two \\\"quoted\\\" bodies\""));
  CHECK_THAT(j, Contains("\"type\": \"sphere\", \"size\": [0.05, 0, 0]"));
  CHECK_THAT(j, Contains("\"frames\": 2, \"return\": -1.5"));
  // Frame 0: both bodies at the origin; frame 1: body b at x = 0.5 (7 numbers per body).
  CHECK_THAT(
      j, Contains("\"poses\": [0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0.5, 0, 0, 1, 0, 0, 0]"));
  CHECK_THAT(j, Contains("\"reward\": [-1.5]"));
  CHECK_THAT(j, Contains("\"continuous\": [[0.25]]"));
  CHECK_THAT(j, Contains("\"categorical\": [[1]]"));
  CHECK_THAT(j, Contains("{\"name\": \"gear\", \"choices\": [\"low\", \"high\"]}"));
}

TEST_CASE("A recording refuses poses, channels and shapes that do not fit its scene", "[recording]") {
  rec::Recording r = two_bodies();
  std::vector<rec::Pose> p(2);
  CHECK_THROWS_WITH(r.frame(p), Contains("call begin_episode() first"));
  r.begin_episode();
  std::vector<rec::Pose> one(1);
  CHECK_THROWS_WITH(r.frame(one), Contains("1 poses, the scene has 2 bodies"));
  const double push[2] = {0, 0};
  const int gear[1] = {0};
  CHECK_THROWS_WITH(r.step(0, push, gear), Contains("2 continuous values"));
  rec::Scene s;
  s.bodies = {"a"};
  rec::Shape bad;
  bad.body = 1;
  s.shapes = {bad};
  CHECK_THROWS_WITH(rec::Recording(s, {}, 0.1), Contains("attached to body 1, the scene has 1 bodies"));
}
