#include "common/world/scene.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "common/core/error.hpp"
#include "common/world/hash.hpp"
#include "world.pb.h"

namespace argus::world {

std::string_view to_string(Kind kind) {
  switch (kind) {
    case Kind::kGround: return "ground";
    case Kind::kBuilding: return "building";
    case Kind::kWall: return "wall";
    case Kind::kObstacle: return "obstacle";
    case Kind::kCar: return "car";
    case Kind::kPerson: return "person";
    case Kind::kMover: return "mover";
  }
  return "unknown";
}

Box MoverState::box() const {
  Box b;
  b.min_m = position_m - Eigen::Vector3d(0.5 * size_m.x(), 0.5 * size_m.y(), 0.0);
  b.max_m = position_m + Eigen::Vector3d(0.5 * size_m.x(), 0.5 * size_m.y(), size_m.z());
  b.kind = kind;
  b.id = id;
  return b;
}

Eigen::Vector2d evaluate_path(const MoverPath& path, double t_s, Eigen::Vector2d* velocity_mps) {
  if (velocity_mps != nullptr) velocity_mps->setZero();
  const auto& w = path.waypoints_m;
  if (w.empty()) return Eigen::Vector2d::Zero();
  const size_t n = w.size();
  const size_t segments = path.loop ? n : n - 1;
  double length = 0.0;
  for (size_t i = 0; i < segments; ++i) length += (w[(i + 1) % n] - w[i]).norm();
  if (n == 1 || length <= 0.0 || !(path.speed_mps > 0.0)) return w.front();

  // Arc length walked, folded into one period: [0, L) for a loop, [0, 2L) back and forth.
  const double period = path.loop ? length : 2.0 * length;
  double s = std::fmod(path.speed_mps * (t_s + path.phase_s), period);
  if (s < 0.0) s += period;
  double direction = 1.0;
  if (!path.loop && s > length) {
    s = period - s;
    direction = -1.0;
  }
  for (size_t i = 0; i < segments; ++i) {
    const Eigen::Vector2d a = w[i];
    const Eigen::Vector2d b = w[(i + 1) % n];
    const double l = (b - a).norm();
    if (l <= 0.0) continue;
    if (s <= l || i + 1 == segments) {
      const Eigen::Vector2d dir = (b - a) / l;
      if (velocity_mps != nullptr) *velocity_mps = direction * path.speed_mps * dir;
      return a + std::min(s, l) * dir;
    }
    s -= l;
  }
  return w.front();  // not reached: the last segment takes any remainder
}

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

// Ids of static boxes start at 1 in build order; 0 is "none".
class Builder {
 public:
  explicit Builder(uint64_t seed) : rng_(seed) { scene_.seed = seed; }

  Box& box(const Vector3d& lo, const Vector3d& hi, Material m, Kind kind) {
    Box b;
    b.min_m = lo;
    b.max_m = hi;
    b.material = m;
    b.top_material = m;
    b.kind = kind;
    b.id = next_id_++;
    b.texture_offset_m = static_cast<float>(rng_.uniform(0.0, 64.0));
    scene_.boxes.push_back(b);
    return scene_.boxes.back();
  }

  GroundPatch& patch(double x0, double y0, double x1, double y1, Material m) {
    GroundPatch g;
    g.x0_m = x0;
    g.y0_m = y0;
    g.x1_m = x1;
    g.y1_m = y1;
    g.material = m;
    g.texture_origin_m = {x0, y0};
    scene_.ground.push_back(g);
    return scene_.ground.back();
  }

  // Four rectangles filling [outer] minus [inner] (inner inside outer).
  void ring(double ix0, double iy0, double ix1, double iy1, double ox0, double oy0, double ox1,
            double oy1, Material m) {
    if (oy0 < iy0) patch(ox0, oy0, ox1, iy0, m);
    if (iy1 < oy1) patch(ox0, iy1, ox1, oy1, m);
    if (ox0 < ix0) patch(ox0, iy0, ix0, iy1, m);
    if (ix1 < ox1) patch(ix1, iy0, ox1, iy1, m);
  }

  // Ground out to `extent` around the centre of [x0,x1]x[y0,y1], at least 10 m beyond it.
  void outer_ground(double x0, double y0, double x1, double y1, double extent, Material m) {
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    const double half = std::max({extent, 0.5 * (x1 - x0) + 10.0, 0.5 * (y1 - y0) + 10.0});
    ring(x0, y0, x1, y1, cx - half, cy - half, cx + half, cy + half, m);
  }

  Tint random_tint(double spread) {
    const double base = rng_.uniform(1.0 - spread, 1.0 + 0.5 * spread);
    return {static_cast<float>(base * rng_.uniform(1.0 - 0.5 * spread, 1.0 + 0.5 * spread)),
            static_cast<float>(base * rng_.uniform(1.0 - 0.5 * spread, 1.0 + 0.5 * spread)),
            static_cast<float>(base * rng_.uniform(1.0 - 0.5 * spread, 1.0 + 0.5 * spread))};
  }

  // A saturated colour for clothing and cars: one channel strong, the others weaker.
  Tint vivid_tint() {
    Tint t;
    const uint64_t strong = rng_.below(3);
    for (int c = 0; c < 3; ++c) {
      t[c] = static_cast<float>(static_cast<uint64_t>(c) == strong ? rng_.uniform(1.1, 1.5)
                                                                    : rng_.uniform(0.3, 1.0));
    }
    return t;
  }

  detail::Rng& rng() { return rng_; }
  Scene& scene() { return scene_; }

 private:
  Scene scene_;
  detail::Rng rng_;
  uint32_t next_id_ = 1;
};

void check(bool ok, const std::string& message) {
  if (!ok) throw usage_error("world config: " + message);
}

// Positions of alternating street/block bands along one axis, starting with street 0
// centred on 0. bands[2k] is street k, bands[2k+1] block k.
std::vector<std::pair<double, double>> city_bands(uint32_t blocks, double block_m,
                                                  const std::vector<double>& widths) {
  std::vector<std::pair<double, double>> bands;
  double pos = -0.5 * widths[0];
  for (uint32_t k = 0; k <= blocks; ++k) {
    const double w = widths[k % widths.size()];
    bands.emplace_back(pos, pos + w);
    pos += w;
    if (k < blocks) {
      bands.emplace_back(pos, pos + block_m);
      pos += block_m;
    }
  }
  return bands;
}

void build_city(const config::WorldConfig& cfg, Builder& b) {
  const auto& c = cfg.city();
  check(c.min_height_m() <= c.max_height_m(), "city.min_height_m above city.max_height_m");
  std::vector<double> widths(c.street_widths_m().begin(), c.street_widths_m().end());
  if (widths.empty()) widths = {8.0, 8.0, 20.0};
  for (double w : widths) {
    check(std::isfinite(w) && w > 2.0 * c.sidewalk_width_m(),
          "city.street_widths_m: every street must be wider than two sidewalks");
  }
  const uint32_t total_blocks = c.blocks_x() * c.blocks_y();
  check(c.parking_lots() <= total_blocks, "city.parking_lots: more than there are blocks");

  const auto xb = city_bands(c.blocks_x(), c.block_size_m(), widths);
  const auto yb = city_bands(c.blocks_y(), c.block_size_m(), widths);

  // Parking blocks: a seeded choice without repetition.
  std::vector<uint32_t> order(total_blocks);
  for (uint32_t i = 0; i < total_blocks; ++i) order[i] = i;
  for (uint32_t i = 0; i + 1 < total_blocks; ++i) {
    const auto j = static_cast<uint32_t>(i + b.rng().below(total_blocks - i));
    std::swap(order[i], order[j]);
  }
  const std::set<uint32_t> parking(order.begin(), order.begin() + c.parking_lots());

  const double sw = c.sidewalk_width_m();
  constexpr Material kFacades[] = {Material::kFacadeBrick, Material::kFacadePanel,
                                   Material::kFacadeGlass};
  for (size_t i = 0; i < xb.size(); ++i) {
    for (size_t j = 0; j < yb.size(); ++j) {
      const auto [x0, x1] = xb[i];
      const auto [y0, y1] = yb[j];
      const bool street_x = i % 2 == 0;  // a street band along x: the street runs along y
      const bool street_y = j % 2 == 0;
      if (street_x && street_y) {
        b.patch(x0, y0, x1, y1, Material::kAsphalt);
      } else if (street_x) {
        // Street running along y: sidewalks at both sides, road between, centre line at v=0.
        if (sw > 0.0) {
          b.patch(x0, y0, x0 + sw, y1, Material::kSidewalk).u_along_y = true;
          b.patch(x1 - sw, y0, x1, y1, Material::kSidewalk).u_along_y = true;
        }
        auto& road = b.patch(x0 + sw, y0, x1 - sw, y1, Material::kRoad);
        road.u_along_y = true;
        road.texture_origin_m = {0.5 * (x0 + x1), y0};
      } else if (street_y) {
        if (sw > 0.0) {
          b.patch(x0, y0, x1, y0 + sw, Material::kSidewalk);
          b.patch(x0, y1 - sw, x1, y1, Material::kSidewalk);
        }
        auto& road = b.patch(x0, y0 + sw, x1, y1 - sw, Material::kRoad);
        road.texture_origin_m = {x0, 0.5 * (y0 + y1)};
      } else {
        const auto block = static_cast<uint32_t>((i / 2) * c.blocks_y() + j / 2);
        if (parking.count(block) != 0) {
          b.patch(x0, y0, x1, y1, Material::kParking);
          // Stalls of the parking texture: columns 16/6 m wide along x, rows of 5 m at
          // v in [1, 6] and [10, 15] modulo 16 m (texture.cpp), cars parked along y.
          const double stall = 16.0 / 6.0;
          std::vector<std::pair<double, double>> stalls;
          for (double sx = x0 + 0.5 * stall; sx + 1.0 < x1; sx += stall) {
            for (double row = y0; row + 16.0 <= y1 + 1.0; row += 16.0) {
              for (double cy : {row + 3.5, row + 12.5}) {
                if (cy + 2.5 <= y1) stalls.emplace_back(sx, cy);
              }
            }
          }
          for (uint32_t k = 0; k < c.cars_per_lot() && !stalls.empty(); ++k) {
            const auto pick = static_cast<size_t>(b.rng().below(stalls.size()));
            const auto [cx, cy] = stalls[pick];
            stalls.erase(stalls.begin() + static_cast<std::ptrdiff_t>(pick));
            auto& car = b.box({cx - 0.9, cy - 2.2, 0.0}, {cx + 0.9, cy + 2.2, 1.5},
                              Material::kCarBody, Kind::kCar);
            car.top_material = Material::kCarBody;
            car.tint = b.vivid_tint();
          }
        } else {
          const uint32_t n = c.lots_per_side();
          const double lot_x = (x1 - x0) / n, lot_y = (y1 - y0) / n;
          for (uint32_t u = 0; u < n; ++u) {
            for (uint32_t v = 0; v < n; ++v) {
              const double h = b.rng().uniform(c.min_height_m(), c.max_height_m());
              const Material m = kFacades[b.rng().below(3)];
              auto& bld = b.box({x0 + u * lot_x, y0 + v * lot_y, 0.0},
                                {x0 + (u + 1) * lot_x, y0 + (v + 1) * lot_y, h}, m,
                                Kind::kBuilding);
              bld.top_material = Material::kRoof;
              bld.tint = b.random_tint(0.25);
            }
          }
        }
      }
    }
  }
  b.outer_ground(xb.front().first, yb.front().first, xb.back().second, yb.back().second,
                 cfg.ground_extent_m(), Material::kGrass);
}

void build_plaza(const config::WorldConfig& cfg, Builder& b) {
  const auto& p = cfg.plaza();
  const double hx = 0.5 * p.size_x_m(), hy = 0.5 * p.size_y_m();
  const double wall_t = 0.5;
  check(p.random_speed_min_mps() <= p.random_speed_max_mps(),
        "plaza.random_speed_min_mps above plaza.random_speed_max_mps");
  check(p.random_people() == 0 || (p.path_margin_m() < hx && p.path_margin_m() < hy),
        "plaza.path_margin_m leaves no room for the people inside the plaza");

  b.patch(-hx, -hy, hx, hy, Material::kPaving);
  b.box({-hx - wall_t, -hy - wall_t, 0}, {hx + wall_t, -hy, p.wall_height_m()}, Material::kWall,
        Kind::kWall);
  b.box({-hx - wall_t, hy, 0}, {hx + wall_t, hy + wall_t, p.wall_height_m()}, Material::kWall,
        Kind::kWall);
  b.box({-hx - wall_t, -hy, 0}, {-hx, hy, p.wall_height_m()}, Material::kWall, Kind::kWall);
  b.box({hx, -hy, 0}, {hx + wall_t, hy, p.wall_height_m()}, Material::kWall, Kind::kWall);

  // Benches along the walls, inside; people keep path_margin_m from the walls.
  if (p.path_margin_m() >= 1.5) {
    for (double sx : {-0.5, 0.5}) {
      const double cx = sx * hx;
      b.box({cx - 1.0, -hy + 0.5, 0}, {cx + 1.0, -hy + 1.0, 0.45}, Material::kConcrete,
            Kind::kObstacle);
      b.box({cx - 1.0, hy - 1.0, 0}, {cx + 1.0, hy - 0.5, 0.45}, Material::kConcrete,
            Kind::kObstacle);
    }
  }

  // Outside: a 6 m street around the walls, then a ring of buildings 15 m deep.
  const double street = 6.0, depth = 15.0;
  const double ox = hx + wall_t + street, oy = hy + wall_t + street;
  b.ring(-hx, -hy, hx, hy, -ox - depth, -oy - depth, ox + depth, oy + depth, Material::kAsphalt);
  if (p.surrounding_buildings()) {
    constexpr Material kFacades[] = {Material::kFacadeBrick, Material::kFacadePanel,
                                     Material::kFacadeGlass};
    auto row = [&](double x0, double y0, double x1, double y1, bool along_x) {
      const double len = along_x ? x1 - x0 : y1 - y0;
      const int n = std::max(1, static_cast<int>(std::lround(len / 15.0)));
      for (int k = 0; k < n; ++k) {
        const double a = k * len / n, c = (k + 1) * len / n;
        const double h = b.rng().uniform(9.0, 24.0);
        Vector3d lo = along_x ? Vector3d(x0 + a, y0, 0) : Vector3d(x0, y0 + a, 0);
        Vector3d hi = along_x ? Vector3d(x0 + c, y1, h) : Vector3d(x1, y0 + c, h);
        auto& bld = b.box(lo, hi, kFacades[b.rng().below(3)], Kind::kBuilding);
        bld.top_material = Material::kRoof;
        bld.tint = b.random_tint(0.25);
      }
    };
    row(-ox - depth, -oy - depth, ox + depth, -oy, true);
    row(-ox - depth, oy, ox + depth, oy + depth, true);
    row(-ox - depth, -oy, -ox, oy, false);
    row(ox, -oy, ox + depth, oy, false);
  }
  b.outer_ground(-ox - depth, -oy - depth, ox + depth, oy + depth, cfg.ground_extent_m(),
                 Material::kGrass);

  // People.
  const Vector3d size(p.person_width_m(), p.person_width_m(), p.person_height_m());
  std::set<uint32_t> ids;
  const double mx = hx - p.path_margin_m(), my = hy - p.path_margin_m();
  for (uint32_t k = 0; k < p.random_people(); ++k) {
    Mover m;
    m.id = k + 1;
    m.kind = Kind::kPerson;
    m.size_m = size;
    m.material = Material::kClothing;
    m.tint = b.vivid_tint();
    for (uint32_t w = 0; w < p.random_waypoints(); ++w) {
      const double x = b.rng().uniform(-mx, mx);
      const double y = b.rng().uniform(-my, my);
      m.path.waypoints_m.emplace_back(x, y);
    }
    m.path.speed_mps = b.rng().uniform(p.random_speed_min_mps(), p.random_speed_max_mps());
    m.path.loop = true;
    m.path.phase_s = b.rng().uniform(0.0, 100.0);
    ids.insert(m.id);
    b.scene().movers.push_back(std::move(m));
  }
  for (int k = 0; k < p.person_size(); ++k) {
    const auto& sp = p.person(k);
    const std::string where = "plaza.person[" + std::to_string(k) + "]";
    check(sp.waypoint_size() > 0, where + ": no waypoint");
    check(ids.insert(sp.id()).second,
          where + ": id " + std::to_string(sp.id()) + " is used by another person");
    Mover m;
    m.id = sp.id();
    m.kind = Kind::kPerson;
    m.size_m = size;
    m.material = Material::kClothing;
    m.tint = b.vivid_tint();
    for (const auto& w : sp.waypoint()) {
      check(std::isfinite(w.x_m()) && std::isfinite(w.y_m()), where + ": waypoint not finite");
      m.path.waypoints_m.emplace_back(w.x_m(), w.y_m());
    }
    check(std::isfinite(sp.phase_s()), where + ".phase_s: not finite");
    m.path.speed_mps = sp.speed_mps();
    m.path.loop = sp.loop();
    m.path.phase_s = sp.phase_s();
    b.scene().movers.push_back(std::move(m));
  }

  // Pillars last: a box draws from the seeded generator, and whatever comes before them must
  // stay as it is in a plaza without pillars.
  for (int k = 0; k < p.pillar_size(); ++k) {
    const auto& q = p.pillar(k);
    const std::string where = "plaza.pillar[" + std::to_string(k) + "]";
    check(std::isfinite(q.x_m()) && std::isfinite(q.y_m()), where + ": position not finite");
    check(std::fabs(q.x_m()) + 0.5 * q.side_m() < hx && std::fabs(q.y_m()) + 0.5 * q.side_m() < hy,
          where + ": outside the plaza");
    const double r = 0.5 * q.side_m();
    b.box({q.x_m() - r, q.y_m() - r, 0}, {q.x_m() + r, q.y_m() + r, q.height_m()}, Material::kConcrete,
          Kind::kObstacle);
  }
}

void build_obstacle_course(const config::WorldConfig& cfg, Builder& b) {
  const auto& o = cfg.obstacle_course();
  const double len = o.length_m(), hw = 0.5 * o.width_m(), h = o.wall_height_m();
  const double wall_t = 0.5;
  check(o.ceiling_start_x_m() + o.ceiling_length_m() <= len,
        "obstacle_course: the ceiling section ends beyond length_m");
  check(o.frontal_obstacle_x_m() + 1.0 <= len,
        "obstacle_course.frontal_obstacle_x_m: beyond the end of the course");
  check(o.frontal_obstacle_width_m() <= o.width_m(),
        "obstacle_course.frontal_obstacle_width_m wider than the corridor");
  check(o.mover_x_m() + 0.5 * o.mover_size_m() <= len,
        "obstacle_course.mover_x_m: beyond the end of the course");
  check(o.mover_size_m() < o.width_m(), "obstacle_course.mover_size_m: wider than the corridor");
  check(o.ceiling_height_m() < h || o.ceiling_length_m() == 0.0,
        "obstacle_course.ceiling_height_m: at or above the walls");

  b.patch(0, -hw, len, hw, Material::kConcrete);
  b.box({0, hw, 0}, {len, hw + wall_t, h}, Material::kWall, Kind::kWall);
  b.box({0, -hw - wall_t, 0}, {len, -hw, h}, Material::kWall, Kind::kWall);
  if (o.ceiling_length_m() > 0.0) {
    auto& ceiling = b.box({o.ceiling_start_x_m(), -hw, o.ceiling_height_m()},
                          {o.ceiling_start_x_m() + o.ceiling_length_m(), hw,
                           o.ceiling_height_m() + 0.3},
                          Material::kConcrete, Kind::kObstacle);
    ceiling.draw_bottom = true;
  }
  if (o.frontal_obstacle_width_m() > 0.0) {
    b.box({o.frontal_obstacle_x_m(), -hw, 0},
          {o.frontal_obstacle_x_m() + 1.0, -hw + o.frontal_obstacle_width_m(), h},
          Material::kHazard, Kind::kObstacle);
  }
  // Pillars at seeded places, kept 2 m clear of the frontal obstacle and the mover's line
  // and 1 m clear of the walls (tries are bounded; a crowded course gets fewer pillars).
  const double ps = o.pillar_size_m();
  const double ylim = std::max(0.0, hw - 1.0 - 0.5 * ps);
  int placed = 0;
  for (int attempt = 0; attempt < 64 * static_cast<int>(o.pillars()) &&
                        placed < static_cast<int>(o.pillars());
       ++attempt) {
    const double x = b.rng().uniform(5.0, std::max(5.0, len - 5.0));
    const double y = b.rng().uniform(-ylim, ylim);
    const bool near_front = x + 0.5 * ps > o.frontal_obstacle_x_m() - 2.0 &&
                            x - 0.5 * ps < o.frontal_obstacle_x_m() + 3.0;
    const bool near_mover = std::abs(x - o.mover_x_m()) < 0.5 * (ps + o.mover_size_m()) + 2.0;
    if (near_front || near_mover) continue;
    b.box({x - 0.5 * ps, y - 0.5 * ps, 0}, {x + 0.5 * ps, y + 0.5 * ps, h}, Material::kConcrete,
          Kind::kObstacle);
    ++placed;
  }
  Mover m;
  m.id = 1;
  m.kind = Kind::kMover;
  m.size_m = {o.mover_size_m(), o.mover_size_m(), o.mover_height_m()};
  m.material = Material::kHazard;
  const double ym = hw - 0.5 * o.mover_size_m();
  m.path.waypoints_m = {{o.mover_x_m(), -ym}, {o.mover_x_m(), ym}};
  m.path.loop = false;
  m.path.speed_mps = o.mover_speed_mps();
  b.scene().movers.push_back(std::move(m));

  b.outer_ground(0, -hw - wall_t, len, hw + wall_t, cfg.ground_extent_m(), Material::kGrass);
}

}  // namespace

Scene build_scene(const config::WorldConfig& config) {
  Builder b(config.seed());
  switch (config.scene()) {
    case config::WorldConfig::CITY: build_city(config, b); break;
    case config::WorldConfig::PLAZA: build_plaza(config, b); break;
    case config::WorldConfig::OBSTACLE_COURSE: build_obstacle_course(config, b); break;
  }
  return std::move(b.scene());
}

}  // namespace argus::world
