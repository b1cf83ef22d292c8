#include "headway/sim/navigation_scenario.hpp"

#include <fmt/printf.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace headway::sim {
namespace {

core::Obstacle Box(const std::string& id, double half_x, double half_y, Eigen::Vector2d at) {
  core::Obstacle ob;
  ob.id = id;
  ob.polygon = {{-half_x, -half_y}, {half_x, -half_y}, {half_x, half_y}, {-half_x, half_y}};
  ob.position = at;
  return ob;
}

}  // namespace

NavigationScenario MakeNavigationScenario(const NavigationScenarioOptions& o, std::uint64_t seed,
                                          int index) {
  if (!(o.length_min >= 20.0 && o.length_max >= o.length_min && o.width_min > 0 &&
        o.width_max >= o.width_min && o.bend_max >= 0 && o.machine_speed > 0 && o.resolution > 0)) {
    throw std::invalid_argument("navigation scenario: invalid options");
  }
  std::mt19937_64 rng(seed * 1000003ull + static_cast<std::uint64_t>(index));
  auto uniform = [&](double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(rng);
  };
  NavigationScenario s;
  s.length = uniform(o.length_min, o.length_max);
  s.width = uniform(o.width_min, o.width_max);
  const double bend = uniform(0.0, o.bend_max);
  const double L = s.length, W = s.width;
  auto centre = [&](double y) { return bend * std::sin(2.0 * M_PI * y / L); };
  auto heading = [&](double y) {  // body yaw of the midline's direction at y
    const double dx = bend * 2.0 * M_PI / L * std::cos(2.0 * M_PI * y / L);
    return std::atan2(-dx, 1.0);  // yaw 0 = +Y; positive yaw turns towards -X
  };
  auto at = [&](double y, double lateral) {  // lateral: metres right of the midline (+X side)
    return Eigen::Vector2d(centre(y) + lateral, y);
  };
  const double margin = 1.0;
  const double x0 = -bend - W / 2 - margin, x1 = bend + W / 2 + margin;
  const int nx = static_cast<int>(std::ceil((x1 - x0) / o.resolution));
  const int ny = static_cast<int>(std::ceil((L + 2 * margin) / o.resolution));
  s.map = core::OccupancyGrid(nx, ny, o.resolution, {x0, -margin}, 100);
  for (int iy = 0; iy < ny; ++iy) {
    const double y = -margin + (iy + 0.5) * o.resolution;
    if (y < 0.0 || y > L) continue;
    for (int ix = 0; ix < nx; ++ix) {
      const double x = x0 + (ix + 0.5) * o.resolution;
      if (std::abs(x - centre(y)) < W / 2) s.map.at(ix, iy) = 0;
    }
  }
  const double y_start = 5.5, y_goal = L - 5.5;  // the 9 m machine fits between the ends
  s.start = {centre(y_start), y_start, heading(y_start)};
  s.goal = {centre(y_goal), y_goal, heading(y_goal)};
  // When the machine's front (4.5 m ahead of its centre), at its speed from the start, is `ahead`
  // metres short of chainage y (seconds).
  auto when = [&](double y, double ahead) {
    return std::max(0.0, (y - ahead - 4.5 - y_start) / o.machine_speed);
  };
  const int mix = index % 3;  // 0 static, 1 moving, 2 both
  std::string what;
  auto add = [&](core::Obstacle ob) {
    what += (what.empty() ? "" : "+") + ob.id;
    s.obstacles.push_back(std::move(ob));
  };
  if (mix != 1) {
    // A shuttle car (1.2 m x 2.4 m) parked against one wall, seen as the machine approaches.
    const double side = uniform(0, 1) < 0.5 ? -1.0 : 1.0;
    const double y = uniform(0.35, 0.55) * L;
    core::Obstacle car =
        Box("parked_car", 0.6, 1.2, at(y, side * (W / 2 - 0.6 - uniform(0.05, 0.3))));
    car.appear = when(y - 1.2, uniform(5.0, 15.0));  // seen 5-15 m ahead
    add(car);
    // A pallet (1 m square) anywhere across the roadway further on.
    const double yp = uniform(0.6, 0.8) * L;
    // Mostly against a wall (the machine can pass), one time in three in the middle (it may not).
    const double wall = uniform(0, 1) < 0.5 ? -1.0 : 1.0;
    const double lateral =
        uniform(0, 1) < 2.0 / 3.0 ? wall * (W / 2 - 0.5 - uniform(0.05, 0.4)) : uniform(-0.5, 0.5);
    core::Obstacle pallet = Box("pallet", 0.5, 0.5, at(yp, lateral));
    pallet.appear = when(yp - 0.5, uniform(3.0, 10.0));  // 3-10 m ahead
    add(pallet);
  }
  if (mix != 0) {
    // A person crossing the roadway ahead of the machine at walking pace, then gone.
    const double yh = uniform(0.3, 0.7) * L;
    const double speed = uniform(0.5, 1.2), dir = uniform(0, 1) < 0.5 ? -1.0 : 1.0;
    core::Obstacle person;
    person.id = "person";
    person.radius = 0.35;
    person.position = at(yh, -dir * (W / 2 - 0.4));
    person.velocity = {dir * speed, 0.0};
    person.appear = when(yh, uniform(1.0, 8.0));  // steps out 1-8 m ahead
    person.vanish = person.appear + (W - 0.8) / speed;
    add(person);
    // A shuttle car driving towards the machine along one side, then into a crosscut (gone).
    const double yc = uniform(0.75, 0.95) * L;
    const double side = uniform(0, 1) < 0.5 ? -1.0 : 1.0;
    core::Obstacle car = Box("shuttle_car", 0.6, 1.2, at(yc, side * (W / 2 - 0.75)));
    car.velocity = {0.0, -uniform(0.3, 1.0)};
    car.appear = uniform(0.0, 10.0);
    car.vanish = car.appear + uniform(5.0, 15.0);
    add(car);
  }
  std::string buf;
  buf = fmt::sprintf("%llu/%d w%.1f l%.0f bend%.1f ", static_cast<unsigned long long>(seed), index,
                     W, L, bend);
  s.name = buf + what;
  return s;
}

}  // namespace headway::sim
