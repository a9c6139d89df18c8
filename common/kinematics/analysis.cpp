#include "common/kinematics/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "common/core/format.hpp"
#include "common/core/geometry.hpp"

namespace argus::kinematics {

PlanResult analyse_plan(const HeadModel& model, const TolerancePlan& plan,
                        Combination combination, const CostToleranceParams& cost) {
  PlanResult out;
  out.name = plan.name;
  out.sweep = tolerance_sweep(model.head, model.feature, model.sweep, plan.tolerance, combination);
  const auto params = model.head.error_params();
  out.cost = plan_cost(params, plan.tolerance, cost);
  if (out.sweep.argmax >= 0) {
    for (const ParamGroup& g : group_by_link(params)) {
      GroupSensitivity s;
      s.name = g.name();
      s.angular = g.kind == ErrorKind::kTheta || g.kind == ErrorKind::kAlpha;
      s.tolerance = plan.tolerance(g.members.front());
      for (int j : g.members) {
        s.sensitivity += out.sweep.sensitivity(j);
        s.contribution += out.sweep.contribution(j);
      }
      out.ranking.push_back(s);
    }
    std::stable_sort(out.ranking.begin(), out.ranking.end(),
                     [](const GroupSensitivity& a, const GroupSensitivity& b) {
                       return a.contribution > b.contribution;
                     });
  }
  return out;
}

namespace {

using format::fixed;

// Pads to `width` characters (UTF-8 code points, not bytes: "θ3" is two characters).
std::string pad(const std::string& s, size_t width) {
  size_t chars = 0;
  for (unsigned char c : s) chars += (c & 0xC0) != 0x80 ? 1 : 0;
  return chars >= width ? s + " " : s + std::string(width - chars, ' ');
}

std::string cost_text(const PlanCost& c) {
  return std::isfinite(c.cost) ? fixed(c.cost, 2) : std::string("inf");
}

}  // namespace

std::string format_table(const HeadModel& model, const std::vector<PlanResult>& results,
                         int top) {
  std::ostringstream o;
  o << "head " << model.name << ": " << model.sweep.samples
    << " configurations, all joints swept together\n";
  for (const PlanResult& r : results) {
    o << "\nplan " << r.name << "\n";
    if (r.sweep.argmax < 0) {
      o << "  no configuration of the sweep gives a stereo point\n";
      continue;
    }
    o << "  max relative error   " << fixed(100.0 * r.sweep.max_relative_error, 3) << " %\n";
    o << "  mean relative error  " << fixed(100.0 * r.sweep.mean_relative_error, 3) << " %\n";
    o << "  cost                 " << cost_text(r.cost);
    if (r.cost.rough > 0) o << "  (" << r.cost.rough << " tolerances by rough machining)";
    if (r.cost.not_achievable > 0) {
      o << "  (" << r.cost.not_achievable << " tolerances at or below delta_a)";
    }
    o << "\n";
    o << "  maximum at sample " << r.sweep.argmax << ":";
    for (int j = 0; j < model.head.joints(); ++j) {
      o << " " << model.head.joint_names[static_cast<size_t>(j)] << " "
        << fixed(geometry::rad_to_deg(r.sweep.q_at_max(j)), 1) << "°";
    }
    o << "\n";
    if (r.sweep.skipped > 0) {
      o << "  " << r.sweep.skipped << " configurations without a stereo point skipped\n";
    }
    o << "  most sensitive:  parameter  tolerance   share of max  sensitivity\n";
    const int n = std::min<int>(top, static_cast<int>(r.ranking.size()));
    for (int i = 0; i < n; ++i) {
      const GroupSensitivity& g = r.ranking[static_cast<size_t>(i)];
      const std::string tol =
          g.angular ? fixed(geometry::rad_to_deg(g.tolerance), 3) + " °"
                    : fixed(g.tolerance / kMmPerInch, 4) + " in";
      const std::string sens =
          g.angular ? fixed(100.0 * g.sensitivity / geometry::rad_to_deg(1.0), 3) + " %/°"
                    : fixed(100.0 * g.sensitivity * kMmPerInch, 3) + " %/in";
      o << "                   " << pad(g.name, 11) << pad(tol, 12)
        << pad(fixed(100.0 * g.contribution, 3) + " %", 14) << sens << "\n";
    }
  }
  return o.str();
}

std::string format_csv(const std::vector<PlanResult>& results) {
  std::ostringstream o;
  o << "plan,max_rel_error_pct,mean_rel_error_pct,cost\n";
  for (const PlanResult& r : results) {
    std::string name = r.name;
    if (name.find_first_of(",\"\n") != std::string::npos) {
      std::string q = "\"";
      for (char c : name) q += c == '"' ? std::string("\"\"") : std::string(1, c);
      name = q + "\"";
    }
    o << name << "," << fixed(100.0 * r.sweep.max_relative_error, 4) << ","
      << fixed(100.0 * r.sweep.mean_relative_error, 4) << "," << cost_text(r.cost) << "\n";
  }
  return o.str();
}

}  // namespace argus::kinematics
