// SPDX-License-Identifier: Apache-2.0
// A natively hybrid lunar lander on Box2D with gym's LunarLander geometry, engines and reward
// (gym/envs/box2d/lunar_lander.py, v2; facts copied as numbers): SCALE 30, 50 Hz, main engine
// power 13, side engines 0.6, lander polygon (-14,17) (-17,0) (-17,-10) (17,-10) (17,0) (14,17)
// / SCALE with density 5 and friction 0.1, legs 2 x 8 / SCALE of density 1 at +-20 / SCALE
// held by motorised revolute joints (torque 40, speed 0.3), 11-chunk terrain with a flat
// helipad between flags, an initial random push of up to 1000 N, gym's 180/60 solver
// iterations. Reward: the change of the shaping -100 |position| - 100 |velocity| - 100 |angle|
// + 10 per leg touching, minus 0.3 per frame of main engine and 0.03 of a side engine (times
// their power); a crash (the hull touches the moon) or leaving the screen ends the episode
// with -100, coming to rest (the hull falls asleep) with +100. 1000-step time limit.
// Action (hybrid): Categorical<4> engine {0 none, 1 main, 2 left, 3 right} and a
// Continuous<1> throttle in [0, 1] mapped to 50-100% power, as gym's continuous version maps
// its commands. Solved is a mean return >= 200.
#pragma once

#include <hympo/hympo.hpp>

#include <array>
#include <cmath>
#include <memory>
#include <string>

#include "box2d_world.hpp"

namespace control {

class LunarLander {
 public:
  using action_space = hympo::HybridSpace<hympo::Continuous<1>, hympo::Categorical<4>>;
  enum Engine { none = 0, main = 1, left = 2, right = 3 };

  static constexpr double fps = 50, scale = 30.0, main_power = 13.0, side_power = 0.6, initial_random = 1000.0;
  static constexpr double leg_away = 20, leg_down = 18, leg_w = 2, leg_h = 8, leg_spring_torque = 40;
  static constexpr double side_engine_height = 14.0, side_engine_away = 12.0;
  static constexpr double viewport_w = 600, viewport_h = 400;
  static constexpr int chunks = 11, episode_steps = 1000;
  static constexpr double dt = 1.0 / fps;  ///< the control period (one world step per action)

  LunarLander() = default;
  LunarLander(const LunarLander&) {}  // a copy starts unbuilt: reset() builds its world
  LunarLander& operator=(const LunarLander&) {
    world_.reset();
    return *this;
  }

  hympo::EnvSpec spec() const {
    hympo::EnvSpec s;
    s.name = "lunar-lander-hybrid";
    s.observation_dims = 8;
    s.action_low = hympo::VectorX::Constant(1, 0);
    s.action_high = hympo::VectorX::Constant(1, 1);
    return s;
  }

  hympo::TimeStep reset(hympo::Rng& rng) {
    rng_ = rng.split();
    build();
    t_ = 0;
    main_frames_ = side_frames_ = 0;
    // One no-op step, as gym's reset does, to settle the legs and read the first state.
    prev_shaping_ = std::nan("");
    step_physics(none, 0.0);
    state_ = state();
    prev_shaping_ = shaping(state_);
    return {hympo::StepType::first, 0.0, 1.0, observation()};
  }

  hympo::TimeStep step(const hympo::Action<action_space>& a) {
    const int engine = a.discrete[0];
    if (engine < 0 || engine > 3)
      throw hympo::EnvironmentError("lunar-lander-hybrid: engine " + std::to_string(engine) + " outside [0, 4)");
    const double throttle = std::fmin(std::fmax(static_cast<double>(a.continuous(0)), 0.0), 1.0);
    const double power = 0.5 + 0.5 * throttle;
    const auto [m_power, s_power] = step_physics(engine, power);
    ++t_;
    state_ = state();
    const double sh = shaping(state_);
    double reward = sh - prev_shaping_;
    prev_shaping_ = sh;
    reward -= m_power * 0.30;
    reward -= s_power * 0.03;
    hympo::StepType type = t_ >= episode_steps ? hympo::StepType::last : hympo::StepType::mid;
    double discount = 1.0;
    if (contacts_.game_over || std::abs(state_[0]) >= 1.0) {
      reward = -100;
      type = hympo::StepType::last;
      discount = 0.0;
      outcome_ = crashed;
    } else if (!lander_->IsAwake()) {
      reward = +100;
      type = hympo::StepType::last;
      discount = 0.0;
      outcome_ = landed;
    } else if (type == hympo::StepType::last) {
      outcome_ = timed_out;
    }
    return {type, reward, discount, observation()};
  }

  /// landed (1 when the episode ended at rest), crashed, main/side engine duty.
  hympo::EpisodeStats episode_stats() const {
    const double n = t_ > 0 ? static_cast<double>(t_) : 1.0;
    return {{"landed", outcome_ == landed ? 1.0 : 0.0},
            {"crashed", outcome_ == crashed ? 1.0 : 0.0},
            {"main_engine_duty", static_cast<double>(main_frames_) / n},
            {"side_engine_duty", static_cast<double>(side_frames_) / n}};
  }

  const std::array<double, 8>& last_state() const { return state_; }
  double helipad_y() const { return helipad_y_; }

  /// The world (null before the first reset), for recordings (recording.hpp).
  const b2World* world() const { return world_.get(); }

 private:
  enum Outcome { running, landed, crashed, timed_out };

  struct Contacts : b2ContactListener {
    b2Body* lander = nullptr;
    std::array<b2Body*, 2> legs{};
    std::array<bool, 2> leg_contact{};
    bool game_over = false;
    void BeginContact(b2Contact* c) override { touch(c, true); }
    void EndContact(b2Contact* c) override { touch(c, false); }
    void touch(b2Contact* c, bool begin) {
      b2Body* a = c->GetFixtureA()->GetBody();
      b2Body* b = c->GetFixtureB()->GetBody();
      if (begin && (a == lander || b == lander)) game_over = true;
      for (int i = 0; i < 2; ++i)
        if (a == legs[static_cast<std::size_t>(i)] || b == legs[static_cast<std::size_t>(i)])
          leg_contact[static_cast<std::size_t>(i)] = begin;
    }
  };

  void build() {
    contacts_ = Contacts{};
    world_ = std::make_unique<b2World>(b2Vec2(0.0f, -10.0f));  // gym: gravity -10, sleeping allowed
    box2d_warm_up();
    world_->SetContactListener(&contacts_);
    outcome_ = running;
    const double W = viewport_w / scale, H = viewport_h / scale;

    // Terrain: chunks + 1 random heights in [0, H/2], a flat helipad around the middle, smoothed.
    std::array<double, chunks + 1> height{};
    for (auto& h : height) h = rng_.uniform(0.0, H / 2);
    std::array<double, chunks> chunk_x{};
    for (int i = 0; i < chunks; ++i) chunk_x[static_cast<std::size_t>(i)] = W / (chunks - 1) * i;
    helipad_y_ = H / 4;
    for (int i = chunks / 2 - 2; i <= chunks / 2 + 2; ++i) height[static_cast<std::size_t>(i)] = helipad_y_;
    std::array<double, chunks> smooth{};
    for (int i = 0; i < chunks; ++i) {
      const auto u = static_cast<std::size_t>(i);
      smooth[u] = 0.33 * (height[u == 0 ? chunks : u - 1] + height[u] + height[u + 1]);  // gym wraps index -1
    }
    b2BodyDef md;
    moon_ = world_->CreateBody(&md);
    b2EdgeShape bottom;
    bottom.SetTwoSided(b2Vec2(0, 0), b2Vec2(static_cast<float>(W), 0));
    moon_->CreateFixture(&bottom, 0.0f);
    for (int i = 0; i + 1 < chunks; ++i) {
      const auto u = static_cast<std::size_t>(i);
      b2EdgeShape e;
      e.SetTwoSided(b2Vec2(static_cast<float>(chunk_x[u]), static_cast<float>(smooth[u])),
                    b2Vec2(static_cast<float>(chunk_x[u + 1]), static_cast<float>(smooth[u + 1])));
      b2FixtureDef f;
      f.shape = &e;
      f.density = 0;
      f.friction = 0.1f;
      moon_->CreateFixture(&f);
    }

    // Lander hull.
    const double initial_y = viewport_h / scale;
    b2BodyDef ld;
    ld.type = b2_dynamicBody;
    ld.position.Set(static_cast<float>(viewport_w / scale / 2), static_cast<float>(initial_y));
    lander_ = world_->CreateBody(&ld);
    const double poly[6][2] = {{-14, 17}, {-17, 0}, {-17, -10}, {17, -10}, {17, 0}, {14, 17}};
    b2Vec2 pts[6];
    for (int i = 0; i < 6; ++i)
      pts[i].Set(static_cast<float>(poly[i][0] / scale), static_cast<float>(poly[i][1] / scale));
    b2PolygonShape hull;
    hull.Set(pts, 6);
    b2FixtureDef hf;
    hf.shape = &hull;
    hf.density = 5.0f;
    hf.friction = 0.1f;
    hf.filter.categoryBits = 0x0010;
    hf.filter.maskBits = 0x001;
    hf.restitution = 0.0f;
    lander_->CreateFixture(&hf);
    lander_->ApplyForceToCenter(b2Vec2(static_cast<float>(rng_.uniform(-initial_random, initial_random)),
                                       static_cast<float>(rng_.uniform(-initial_random, initial_random))),
                                true);
    contacts_.lander = lander_;

    // Legs on spring-like motorised joints.
    for (int k = 0; k < 2; ++k) {
      const int i = k == 0 ? -1 : +1;
      b2BodyDef bd;
      bd.type = b2_dynamicBody;
      bd.position.Set(static_cast<float>(viewport_w / scale / 2 - i * leg_away / scale), static_cast<float>(initial_y));
      bd.angle = static_cast<float>(i * 0.05);
      b2Body* leg = world_->CreateBody(&bd);
      b2PolygonShape ls;
      ls.SetAsBox(static_cast<float>(leg_w / scale), static_cast<float>(leg_h / scale));
      b2FixtureDef lf;
      lf.shape = &ls;
      lf.density = 1.0f;
      lf.restitution = 0.0f;
      lf.filter.categoryBits = 0x0020;
      lf.filter.maskBits = 0x001;
      leg->CreateFixture(&lf);
      b2RevoluteJointDef rj;
      rj.bodyA = lander_;
      rj.bodyB = leg;
      rj.localAnchorA.Set(0, 0);
      rj.localAnchorB.Set(static_cast<float>(i * leg_away / scale), static_cast<float>(leg_down / scale));
      rj.enableMotor = true;
      rj.enableLimit = true;
      rj.maxMotorTorque = static_cast<float>(leg_spring_torque);
      rj.motorSpeed = static_cast<float>(0.3 * i);
      if (i == -1) {
        rj.lowerAngle = 0.9f - 0.5f;
        rj.upperAngle = 0.9f;
      } else {
        rj.lowerAngle = -0.9f;
        rj.upperAngle = -0.9f + 0.5f;
      }
      world_->CreateJoint(&rj);
      contacts_.legs[static_cast<std::size_t>(k)] = leg;
      legs_[static_cast<std::size_t>(k)] = leg;
    }
  }

  // Fires the engine (power in [0.5, 1]) and steps the world; returns the (main, side) power used.
  std::pair<double, double> step_physics(int engine, double power) {
    const double angle = lander_->GetAngle();
    const double tip[2] = {std::sin(angle), std::cos(angle)};
    const double side[2] = {-tip[1], tip[0]};
    const double disp[2] = {rng_.uniform(-1.0, 1.0) / scale, rng_.uniform(-1.0, 1.0) / scale};
    const b2Vec2 p = lander_->GetPosition();
    double m_power = 0, s_power = 0;
    if (engine == main) {
      m_power = power;
      const double ox = tip[0] * (4 / scale + 2 * disp[0]) + side[0] * disp[1];
      const double oy = -tip[1] * (4 / scale + 2 * disp[0]) - side[1] * disp[1];
      lander_->ApplyLinearImpulse(
          b2Vec2(static_cast<float>(-ox * main_power * m_power), static_cast<float>(-oy * main_power * m_power)),
          b2Vec2(static_cast<float>(p.x + ox), static_cast<float>(p.y + oy)), true);
      ++main_frames_;
    } else if (engine == left || engine == right) {
      s_power = power;
      const double direction = engine == left ? -1.0 : 1.0;
      const double ox = tip[0] * disp[0] + side[0] * (3 * disp[1] + direction * side_engine_away / scale);
      const double oy = -tip[1] * disp[0] - side[1] * (3 * disp[1] + direction * side_engine_away / scale);
      const b2Vec2 at(static_cast<float>(p.x + ox - tip[0] * 17 / scale),
                      static_cast<float>(p.y + oy + tip[1] * side_engine_height / scale));
      lander_->ApplyLinearImpulse(
          b2Vec2(static_cast<float>(-ox * side_power * s_power), static_cast<float>(-oy * side_power * s_power)), at,
          true);
      ++side_frames_;
    }
    world_->Step(static_cast<float>(1.0 / fps), 6 * 30, 2 * 30);
    return {m_power, s_power};
  }

  std::array<double, 8> state() const {
    const b2Vec2 pos = lander_->GetPosition(), vel = lander_->GetLinearVelocity();
    const double hw = viewport_w / scale / 2, hh = viewport_h / scale / 2;
    return {(pos.x - hw) / hw,
            (pos.y - (helipad_y_ + leg_down / scale)) / hh,
            vel.x * hw / fps,
            vel.y * hh / fps,
            lander_->GetAngle(),
            20.0 * lander_->GetAngularVelocity() / fps,
            contacts_.leg_contact[0] ? 1.0 : 0.0,
            contacts_.leg_contact[1] ? 1.0 : 0.0};
  }

  static double shaping(const std::array<double, 8>& s) {
    return -100 * std::sqrt(s[0] * s[0] + s[1] * s[1]) - 100 * std::sqrt(s[2] * s[2] + s[3] * s[3]) -
           100 * std::abs(s[4]) + 10 * s[6] + 10 * s[7];
  }

  hympo::VectorX observation() const {
    hympo::VectorX o(8);
    for (int i = 0; i < 8; ++i) o(i) = static_cast<float>(state_[static_cast<std::size_t>(i)]);
    return o;
  }

  hympo::Rng rng_{0};
  Contacts contacts_;
  std::unique_ptr<b2World> world_;
  b2Body* moon_ = nullptr;
  b2Body* lander_ = nullptr;
  std::array<b2Body*, 2> legs_{};
  std::array<double, 8> state_{};
  double helipad_y_ = 0, prev_shaping_ = 0;
  int t_ = 0;
  std::int64_t main_frames_ = 0, side_frames_ = 0;
  Outcome outcome_ = running;
};

}  // namespace control
