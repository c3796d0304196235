/// @file recording.hpp
/// `rec::Recording`: episodes of a policy acting, in a small engine-free JSON format that the
/// browser viewer (viewer/) draws: a static scene of primitive shapes attached to bodies, each
/// body's pose per frame, and per-step channels (the reward, each continuous action, each
/// categorical choice under its name, task signals such as a wrist force). The learner and the
/// loops never see it: a program's evaluation records what its environment shows
/// (`rec::Scene` and the bodies' poses, from the task) and the actions it sent.
///
/// The format (docs/design.md, "Recordings"), version 1:
/// ```
/// {"format": "hympo-recording", "version": 1, "name": ..., "planar": false, "dt": 0.05,
///  "bodies": ["peg", ...],
///  "shapes": [{"type": "box", "size": [x, y, z], "color": [r, g, b, a], "body": 0,
///              "pos": [x, y, z], "quat": [w, x, y, z]}, ...],   // body -1: the world
///  "continuous": ["vx", ...], "categorical": [{"name": "mode", "choices": ["coarse", "fine"]}],
///  "signals": ["force_z", ...],
///  "episodes": [{"frames": F, "poses": [F x bodies x 7 numbers: x y z qw qx qy qz],
///                "reward": [F-1], "continuous": [[F-1] per name], "categorical": [[F-1] per name],
///                "signals": [[F-1] per name], "return": R}]}
/// ```
/// Shapes: "box" (size: full extents), "sphere" (size[0]: radius), "capsule" and "cylinder"
/// (size[0]: radius, size[1]: length along the local z axis), "plane" (pos: a point, quat: its
/// z axis the normal), and for planar scenes "polygon" (points: [[x, y], ...] in the body's
/// frame) and "circle" (size[0]: radius); planar poses use x, y and the rotation about z.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cmath>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "hympo/core/error.hpp"
#include "hympo/core/file.hpp"

namespace hympo::rec {

struct Shape {
  std::string type = "box";
  std::array<double, 3> size{0.1, 0.1, 0.1};
  std::array<double, 4> color{0.7, 0.7, 0.7, 1.0};
  int body = -1;  ///< index into Scene::bodies, -1: fixed in the world
  std::array<double, 3> pos{0, 0, 0};
  std::array<double, 4> quat{1, 0, 0, 0};       ///< w, x, y, z (in the body's frame)
  std::vector<std::array<double, 2>> points{};  ///< "polygon" only
};

struct Scene {
  std::string name;
  bool planar = false;
  std::vector<std::string> bodies;
  std::vector<Shape> shapes;
};

struct Pose {
  std::array<double, 3> pos{0, 0, 0};
  std::array<double, 4> quat{1, 0, 0, 0};
};

/// What a recording's channels are called: continuous action dims, categorical dims with their
/// choices' names, and task signals.
struct Channels {
  std::vector<std::string> continuous;
  struct Categorical {
    std::string name;
    std::vector<std::string> choices;
  };
  std::vector<Categorical> categorical;
  std::vector<std::string> signals;
};

class Recording {
 public:
  Recording(Scene scene, Channels channels, double dt) : scene_(std::move(scene)), ch_(std::move(channels)), dt_(dt) {
    for (const auto& s : scene_.shapes)
      if (s.body < -1 || s.body >= static_cast<int>(scene_.bodies.size()))
        throw ConfigError("rec::Recording: a " + s.type + " shape is attached to body " + std::to_string(s.body) +
                          ", the scene has " + std::to_string(scene_.bodies.size()) + " bodies");
  }

  /// Starts an episode; then frame() for each observation, step() between two frames.
  void begin_episode() {
    episodes_.emplace_back();
    auto& e = episodes_.back();
    e.continuous.resize(ch_.continuous.size());
    e.categorical.resize(ch_.categorical.size());
    e.signals.resize(ch_.signals.size());
  }
  /// The bodies' poses at one observation (one per Scene::bodies, in order).
  void frame(std::span<const Pose> poses) {
    auto& e = current("frame");
    if (poses.size() != scene_.bodies.size())
      throw DimensionError("rec::Recording::frame: " + std::to_string(poses.size()) + " poses, the scene has " +
                           std::to_string(scene_.bodies.size()) + " bodies");
    for (const Pose& p : poses) {
      e.poses.insert(e.poses.end(), p.pos.begin(), p.pos.end());
      e.poses.insert(e.poses.end(), p.quat.begin(), p.quat.end());
    }
    ++e.frames;
  }
  /// One environment step: the reward, the continuous action and the choices sent, the signals.
  void step(double reward, std::span<const double> continuous, std::span<const int> choices,
            std::span<const double> signals = {}) {
    auto& e = current("step");
    auto check = [](const char* what, std::size_t got, std::size_t want) {
      if (got != want)
        throw DimensionError(std::string("rec::Recording::step: ") + std::to_string(got) + " " + what + ", the " +
                             "recording's channels name " + std::to_string(want));
    };
    check("continuous values", continuous.size(), ch_.continuous.size());
    check("choices", choices.size(), ch_.categorical.size());
    check("signals", signals.size(), ch_.signals.size());
    e.reward.push_back(reward);
    e.ret += reward;
    for (std::size_t i = 0; i < continuous.size(); ++i) e.continuous[i].push_back(continuous[i]);
    for (std::size_t i = 0; i < choices.size(); ++i) e.categorical[i].push_back(choices[i]);
    for (std::size_t i = 0; i < signals.size(); ++i) e.signals[i].push_back(signals[i]);
  }

  std::size_t episodes() const { return episodes_.size(); }
  const Scene& scene() const { return scene_; }

  /// The recording as JSON (numbers with 6 significant digits).
  std::string json() const {
    std::string o = "{\"format\": \"hympo-recording\", \"version\": 1, \"name\": " + quote(scene_.name) +
                    ", \"planar\": " + (scene_.planar ? "true" : "false") + ", \"dt\": " + num(dt_) +
                    ",\n \"bodies\": " + strings(scene_.bodies) + ",\n \"shapes\": [";
    for (std::size_t i = 0; i < scene_.shapes.size(); ++i) {
      const Shape& s = scene_.shapes[i];
      o += std::string(i ? ",\n  " : "\n  ") + "{\"type\": " + quote(s.type) + ", \"size\": " + nums(s.size) +
           ", \"color\": " + nums(s.color) + ", \"body\": " + std::to_string(s.body) + ", \"pos\": " + nums(s.pos) +
           ", \"quat\": " + nums(s.quat);
      if (!s.points.empty()) {
        o += ", \"points\": [";
        for (std::size_t k = 0; k < s.points.size(); ++k) o += (k ? ", " : "") + nums(s.points[k]);
        o += "]";
      }
      o += "}";
    }
    o += "],\n \"continuous\": " + strings(ch_.continuous) + ", \"categorical\": [";
    for (std::size_t i = 0; i < ch_.categorical.size(); ++i)
      o += (i ? ", " : "") + std::string("{\"name\": ") + quote(ch_.categorical[i].name) +
           ", \"choices\": " + strings(ch_.categorical[i].choices) + "}";
    o += "], \"signals\": " + strings(ch_.signals) + ",\n \"episodes\": [";
    for (std::size_t i = 0; i < episodes_.size(); ++i) {
      const Episode& e = episodes_[i];
      o += std::string(i ? ",\n  " : "\n  ") + "{\"frames\": " + std::to_string(e.frames) +
           ", \"return\": " + num(e.ret) + ",\n   \"poses\": " + nums(e.poses) + ",\n   \"reward\": " + nums(e.reward) +
           ",\n   \"continuous\": " + lists(e.continuous) + ",\n   \"categorical\": " + lists(e.categorical) +
           ",\n   \"signals\": " + lists(e.signals) + "}";
    }
    return o + "]}\n";
  }
  /// Writes json() atomically (IoError on failure, an existing file left as it was).
  void save(const std::string& path) const { io::atomic_write(path, json()); }

 private:
  struct Episode {
    int frames = 0;
    double ret = 0;
    std::vector<double> poses, reward;
    std::vector<std::vector<double>> continuous, signals;
    std::vector<std::vector<int>> categorical;
  };
  Episode& current(const char* who) {
    if (episodes_.empty()) throw Error(std::string("rec::Recording::") + who + ": call begin_episode() first");
    return episodes_.back();
  }
  static std::string num(double v) {
    if (!std::isfinite(v)) return "null";
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
  }
  static std::string num(int v) { return std::to_string(v); }
  template <class C>
  static std::string nums(const C& c) {
    std::string s = "[";
    bool first = true;
    for (const auto& v : c) {
      s += (first ? "" : ", ") + num(v);
      first = false;
    }
    return s + "]";
  }
  template <class C>
  static std::string lists(const C& c) {
    std::string s = "[";
    for (std::size_t i = 0; i < c.size(); ++i) s += (i ? ", " : "") + nums(c[i]);
    return s + "]";
  }
  static std::string quote(const std::string& t) {
    std::string s = "\"";
    for (const char ch : t) {
      if (ch == '"' || ch == '\\') {
        s += '\\';
        s += ch;
      } else if (static_cast<unsigned char>(ch) < 0x20) {
        char b[8];
        std::snprintf(b, sizeof b, "\\u%04x", ch);
        s += b;
      } else {
        s += ch;
      }
    }
    return s + "\"";
  }
  static std::string strings(const std::vector<std::string>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + quote(v[i]);
    return s + "]";
  }

  Scene scene_;
  Channels ch_;
  double dt_ = 0;
  std::vector<Episode> episodes_;
};

}  // namespace hympo::rec
