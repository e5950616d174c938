// SPDX-License-Identifier: MIT
#include "suites/vpam/world.h"

#include <algorithm>
#include <cmath>

namespace osil::vpam {
namespace {

// Keeps the smallest reported fraction, or stops at the first hit.
class ContactCallback : public b2RayCastCallback {
 public:
  explicit ContactCallback(bool closest) : closest_(closest) {}
  float ReportFixture(b2Fixture*, const b2Vec2&, const b2Vec2&, float fraction) override {
    fraction_ = std::min(fraction_, fraction);
    return closest_ ? fraction : 0.0f;
  }
  float fraction() const { return fraction_; }

 private:
  bool closest_;
  float fraction_ = 2.0f;
};

b2Vec2 v(double x, double y) { return b2Vec2(static_cast<float>(x), static_cast<float>(y)); }

// Fraction along [a0, a1] (a moving coordinate, a0 != a1) of the first point of the closed interval [lo, hi].
double first_in_interval(float a0, float a1, float lo, float hi) {
  const float amin = std::min(a0, a1), amax = std::max(a0, a1);
  if (hi < amin || lo > amax) return 2.0;
  const float entry = a1 > a0 ? std::max(lo, a0) : std::min(hi, a0);
  return static_cast<double>((entry - a0) / (a1 - a0));
}

}  // namespace

World::World() : world_(std::make_unique<b2World>(b2Vec2(0.0f, 0.0f))) {}

World::~World() = default;

void World::set_walls(const std::vector<Segment>& walls) {
  if (walls_body_) world_->DestroyBody(walls_body_);
  walls_ = walls;
  vertical_walls_.clear();
  horizontal_walls_.clear();
  b2BodyDef def;
  def.type = b2_staticBody;
  walls_body_ = world_->CreateBody(&def);
  for (const Segment& s : walls_) {
    b2EdgeShape edge;
    edge.SetTwoSided(v(s.x0, s.y0), v(s.x1, s.y1));
    walls_body_->CreateFixture(&edge, 0.0f);
    const float x0 = static_cast<float>(s.x0), x1 = static_cast<float>(s.x1);
    const float y0 = static_cast<float>(s.y0), y1 = static_cast<float>(s.y1);
    if (x0 == x1) vertical_walls_[x0].push_back({std::min(y0, y1), std::max(y0, y1)});
    if (y0 == y1) horizontal_walls_[y0].push_back({std::min(x0, x1), std::max(x0, x1)});
  }
  flush_broadphase();
}

void World::set_obstacles(const std::vector<Rect>& obstacles) {
  if (obstacles_body_) world_->DestroyBody(obstacles_body_);
  obstacles_body_ = nullptr;
  obstacles_ = obstacles;
  if (!obstacles_.empty()) {
    b2BodyDef def;
    def.type = b2_staticBody;
    obstacles_body_ = world_->CreateBody(&def);
    for (const Rect& r : obstacles_) {
      b2PolygonShape box;
      box.SetAsBox(static_cast<float>(r.hx), static_cast<float>(r.hy), v(r.cx, r.cy), 0.0f);
      obstacles_body_->CreateFixture(&box, 0.0f);
    }
  }
  flush_broadphase();
}

void World::flush_broadphase() {
  // Every new fixture's proxy enters the broad-phase's move buffer, which only b2World::Step empties, and each
  // destroyed proxy is searched for in it linearly: without a step the buffer grows with every reset and a reset
  // slows from about 4 to 26 us after 200k of them. A zero-length step pairs the moved proxies (static against
  // static, so no contacts) and empties it; the tree, and so every ray cast, is unchanged.
  world_->Step(0.0f, 0, 0);
}

double World::collinear_contact(double x0, double y0, double x1, double y1) const {
  const float fx0 = static_cast<float>(x0), fx1 = static_cast<float>(x1);
  const float fy0 = static_cast<float>(y0), fy1 = static_cast<float>(y1);
  double best = 2.0;
  if (fx0 == fx1 && fy0 != fy1) {
    auto it = vertical_walls_.find(fx0);
    if (it != vertical_walls_.end())
      for (const auto& [lo, hi] : it->second) best = std::min(best, first_in_interval(fy0, fy1, lo, hi));
  } else if (fy0 == fy1 && fx0 != fx1) {
    auto it = horizontal_walls_.find(fy0);
    if (it != horizontal_walls_.end())
      for (const auto& [lo, hi] : it->second) best = std::min(best, first_in_interval(fx0, fx1, lo, hi));
  }
  return best;
}

double World::cast(double x0, double y0, double x1, double y1, bool closest, bool collinear) const {
  const b2Vec2 p0 = v(x0, y0), p1 = v(x1, y1);
  if (p0.x == p1.x && p0.y == p1.y) return 2.0;  // Box2D asserts on zero-length rays.
  double best = collinear ? collinear_contact(x0, y0, x1, y1) : 2.0;
  if (!closest && best <= 1.0) return best;
  ContactCallback callback(closest);
  world_->RayCast(&callback, p0, p1);
  return std::min(best, static_cast<double>(callback.fraction()));
}

double World::first_contact(double x0, double y0, double x1, double y1) const { return cast(x0, y0, x1, y1, true); }

bool World::any_contact(double x0, double y0, double x1, double y1) const { return cast(x0, y0, x1, y1, false) <= 1.0; }

void World::rays(double x, double y, double length, double diagonal_length, float* out, bool collinear_block) const {
  for (int r = 0; r < kNumRays; ++r) {
    const bool diagonal = kRayDir[r][0] != 0 && kRayDir[r][1] != 0;
    const double len = diagonal ? diagonal_length : length;
    const double scale = diagonal ? len / std::sqrt(2.0) : len;
    const double f = cast(x, y, x + kRayDir[r][0] * scale, y + kRayDir[r][1] * scale, true, collinear_block);
    out[r] = static_cast<float>(std::min(f, 1.0) * len);
  }
}

}  // namespace osil::vpam
