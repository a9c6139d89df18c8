// nav_closed_loop_tool GOAL_X GOAL_Y [--tl T_L] [--advance M] [--lookahead M] [--timeout S]
//                      [--csv FILE] [--png-every N --png-prefix PREFIX]
// Runs one closed-loop mission (closed_loop.hpp), prints the summary; with --csv writes the
// per-frame diagnostics of the navigate phase. A tuning aid, not installed.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "common/core/error.hpp"
#include "services/uav_navigator/offline/closed_loop.hpp"
#include "services/uav_navigator/offline/obstacle_course.hpp"

int main(int argc, char** argv) {
  using namespace argus::nav;
  if (argc < 3) {
    std::cerr << "usage: nav_closed_loop_tool GOAL_X GOAL_Y [--tl T] [--advance M] [--lookahead M] "
                 "[--timeout S] [--csv FILE] [--png-every N --png-prefix P]\n";
    return 2;
  }
  // GOAL "course" "-": the egomotion_sensors obstacle course mission (obstacle_course.hpp).
  const bool course = std::string(argv[1]) == "course";
  ClosedLoopParams p = course ? obstacle_course_mission() : ClosedLoopParams{};
  if (!course) p.goal = {std::atof(argv[1]), std::atof(argv[2])};
  std::string csv_path, png_prefix = "frame";
  int png_every = 0;
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const double v = std::atof(argv[i + 1]);
    if (k == "--tl") p.strategy.junction_threshold = v;
    else if (k == "--advance") p.strategy.turn_advance_m = v;
    else if (k == "--lookahead") p.strategy.decision_lookahead_m = v;
    else if (k == "--rearm") p.strategy.rearm_distance_m = v;
    else if (k == "--confirm") p.strategy.junction_confirm_frames = static_cast<int>(v);
    else if (k == "--alpha") p.strategy.hs.alpha = static_cast<float>(v);
    else if (k == "--iters") p.strategy.hs.iterations = static_cast<int>(v);
    else if (k == "--template") p.strategy.template_width_frac = v;
    else if (k == "--speed") p.strategy.cruise_speed_mps = v;
    else if (k == "--timeout") p.timeout_s = v;
    else if (k == "--start-x") p.start_position_m.x() = v;
    else if (k == "--start-y") p.start_position_m.y() = v;
    else if (k == "--start-yaw-deg") p.start_yaw_rad = v * 0.017453292519943295;
    else if (k == "--accumulate") p.strategy.accumulate_yaw = v != 0;
    else if (k == "--derotate") p.derotate_with_camera = v != 0;
    else if (k == "--median") p.strategy.statistics_median = static_cast<int>(v);
    else if (k == "--gap") p.strategy.flow_frame_gap = static_cast<int>(v);
    else if (k == "--width") p.width_px = static_cast<int>(v);
    else if (k == "--height") p.height_px = static_cast<int>(v);
    else if (k == "--goal-x") p.goal.x_m = v;
    else if (k == "--goal-y") p.goal.y_m = v;
    else if (k == "--altitude") p.takeoff_altitude_m = p.mission.cruise_altitude_m = v;
    else if (k == "--mover-speed") p.world.mutable_obstacle_course()->set_mover_speed_mps(v);
    else if (k == "--pillars") p.world.mutable_obstacle_course()->set_pillars(static_cast<unsigned>(v));
    else if (k == "--world-seed") p.world.set_seed(static_cast<uint64_t>(v));
    else if (k == "--ego-speed") {
      for (auto& s : p.ego_strategy.direction_speed_mps) s *= v;
    } else if (k == "--ego-baseline") p.ego_strategy.baseline_frames = static_cast<int>(v);
    else if (k == "--ego-vehicle-motion") p.ego_strategy.motion_from_vehicle_state = v != 0;
    else if (k == "--csv") csv_path = argv[i + 1];
    else if (k == "--png-every") png_every = static_cast<int>(v);
    else if (k == "--png-prefix") png_prefix = argv[i + 1];
    else {
      std::cerr << "unknown option " << k << "\n";
      return 2;
    }
  }
  std::ofstream csv;
  if (!csv_path.empty()) {
    csv.open(csv_path);
    csv << "frame,t,x,y,z,yaw,phase,state,flow,paused,mean_flow,cc,psi1,post,ce,psi2,valid,vxl,vxr,vyl,vyr,vml,vmr,"
           "ratio,below,jframe,armed,junction,action,yaw_ref,speed\n";
  }
  try {
    const auto s = run_closed_loop(p, [&](const FrameRecord& r) {
      if (png_every > 0 && r.frame % png_every == 0) {
        cv::imwrite(png_prefix + std::to_string(r.frame) + ".png", r.image);
      }
      if (!csv.is_open()) return;
      if (r.ego_diagnostics != nullptr) {
        csv << r.frame << "," << static_cast<double>(r.view.stamp_ns) * 1e-9 << "," << r.view.position_m.x() << ","
            << r.view.position_m.y() << "," << r.view.position_m.z() << "," << r.view.yaw_rad << ","
            << to_string(r.phase) << ",\"" << r.ego_diagnostics->why << "\"," << r.command.yaw_ref_rad << ","
            << r.command.forward_speed_mps << "," << r.command.vertical_speed_mps << ","
            << r.ego_diagnostics->tracked_points << "," << r.ego_diagnostics->static_points << ","
            << r.ego_diagnostics->dynamic_points << "," << r.ego_diagnostics->outlier_points;
        for (const auto& sr : r.ego_diagnostics->sensors) csv << "," << sr.dynamic_points;
        csv << "\n";
        return;
      }
      csv << r.frame << "," << static_cast<double>(r.view.stamp_ns) * 1e-9 << "," << r.view.position_m.x() << ","
          << r.view.position_m.y() << "," << r.view.position_m.z() << "," << r.view.yaw_rad << ","
          << to_string(r.phase);
      if (r.diagnostics != nullptr) {
        const auto& d = *r.diagnostics;
        csv << "," << to_string(d.state) << "," << d.flow_computed << "," << d.flow_paused << "," << d.mean_flow_px
            << "," << d.template_centre_px << "," << d.psi_p1_rad << "," << d.post_turn << "," << d.expected_centre_px
            << "," << d.psi_p2_rad << "," << d.statistics_valid << "," << d.statistics.var_x_left << ","
            << d.statistics.var_x_right << "," << d.statistics.var_y_left << "," << d.statistics.var_y_right << ","
            << d.v_ml_median << "," << d.v_mr_median << "," << d.ratio << ","
            << d.below_threshold << "," << d.junction_frame << "," << d.junction_armed << "," << d.junction << ","
            << (d.junction ? to_string(d.decision.action) : "") << "," << r.command.yaw_ref_rad << ","
            << r.command.forward_speed_mps;
      }
      csv << "\n";
    });
    std::cout << format_summary(s);
  } catch (const argus::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
