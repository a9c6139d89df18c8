// argus report mission RECORDING -o PICTURE.png: the summary of a recorded uav_mission and its
// picture (services/uav_navigator/report does the work; this reads the recording).
// argus report tracks: report_tracks_command.cpp.

#include <iostream>
#include <map>

#include "argus/msg/navigationPubSubTypes.h"
#include "argus/msg/vehiclePubSubTypes.h"
#include "common/config/loader.hpp"
#include "common/core/error.hpp"
#include "common/core/time.hpp"
#include "common/dds/cdr_decode.hpp"
#include "common/dds/topics.hpp"
#include "common/record/mcap_reader.hpp"
#include "common/viz/line_plot.hpp"
#include "services/argus/commands.hpp"
#include "services/uav_navigator/report/mission_report.hpp"
#include "world.pb.h"

namespace argus::cli {
namespace {

struct ReadCounts {
  uint64_t states = 0, diagnostics = 0, events = 0, undecodable = 0;
};

nav::report::MissionLog read_mission(const std::string& path, ReadCounts& counts) {
  nav::report::MissionLog log;
  msg::VehicleState state;
  msg::NavDiagnostics diag;
  msg::MissionEvent event;
  bool have_phase = false;
  nav::report::Phase last_phase = nav::report::Phase::kTakeOff;
  const auto on_message = [&](const std::string& topic, const record::MessageView& m) {
    if (topic == topics::kVehicleState) {
      if (!dds::decode_cdr<msg::VehicleStatePubSubType>(m.data, state)) return (void)++counts.undecodable;
      ++counts.states;
      const auto& p = state.T_world_body().position_m();
      nav::report::StateSample st;
      st.t_s = time::ns_to_s(state.header().stamp_ns());
      st.position_m = {p.x(), p.y(), p.z()};
      st.yaw_rad = state.euler_rpy_rad().z();
      st.landed = state.landed();
      st.collided = state.collided();
      log.states.push_back(st);
    } else if (topic == topics::kNavDiagnostics) {
      if (!dds::decode_cdr<msg::NavDiagnosticsPubSubType>(m.data, diag)) return (void)++counts.undecodable;
      ++counts.diagnostics;
      const double t = time::ns_to_s(diag.header().stamp_ns());
      log.goal = nav::Goal{diag.goal_m().x(), diag.goal_m().y()};
      log.strategy = diag.strategy().to_string();
      const auto phase = static_cast<nav::report::Phase>(static_cast<int>(diag.phase()));
      if (!have_phase || phase != last_phase) log.phases.push_back({t, phase});
      have_phase = true;
      last_phase = phase;
      if (diag.has_flow_junction() && diag.flow_junction().junction()) {
        const auto& f = diag.flow_junction();
        nav::report::JunctionSample j;
        j.t_s = t;
        j.position_m = {diag.position_m().x(), diag.position_m().y()};
        j.action = f.action().to_string();
        j.distance_straight_m = f.distance_straight_m();
        j.distance_left_m = f.distance_left_m();
        j.distance_right_m = f.distance_right_m();
        j.v_ml = f.v_ml_median();
        j.v_mr = f.v_mr_median();
        j.ratio = f.ratio();
        log.junctions.push_back(j);
      }
    } else if (topic == topics::kMissionEvent) {
      if (!dds::decode_cdr<msg::MissionEventPubSubType>(m.data, event)) return (void)++counts.undecodable;
      ++counts.events;
      nav::report::EventKind kind = nav::report::EventKind::kTakeOff;
      switch (event.kind()) {
        case msg::MISSION_TAKEOFF: kind = nav::report::EventKind::kTakeOff; break;
        case msg::MISSION_COLLISION: kind = nav::report::EventKind::kCollision; break;
        case msg::MISSION_LANDED: kind = nav::report::EventKind::kLanded; break;
        case msg::MISSION_GOAL_REACHED: kind = nav::report::EventKind::kGoalReached; break;
      }
      nav::report::EventSample e;
      e.t_s = time::ns_to_s(event.header().stamp_ns());
      e.kind = kind;
      e.position_m = {event.position_m().x(), event.position_m().y(), event.position_m().z()};
      e.text = event.text().to_string();
      log.events.push_back(e);
    }
  };
  const record::ScanReport r = record::scan_mcap_by_topic(path, on_message);
  for (const auto& p : r.problems) std::cerr << "argus report: " << path << ": " << p << "\n";
  return log;
}

}  // namespace

Command add_report(CLI::App& app) {
  app.require_subcommand(1);
  struct Options {
    std::string file, out, world;
    double land_radius_m = 1.0;
  };
  auto o = std::make_shared<Options>();
  auto* mission = app.add_subcommand("mission", "Summary and picture of a recorded uav_mission");
  mission->add_option("file", o->file, "Recording (.mcap) with vehicle/state, nav/diagnostics, vehicle/mission_event")
      ->required()
      ->check(CLI::ExistingFile);
  mission->add_option("-o,--output", o->out, "Picture (PNG): the path over the city map, junction decisions marked");
  mission->add_option("--world", o->world,
                      "World config (text WorldConfig, common/config/proto/world.proto) the mission flew in "
                      "(default: the embedded city, as deploy/uav_mission)");
  mission->add_option("--land-radius", o->land_radius_m, "A landing this close to the goal counts as reached [m]")
      ->check(CLI::PositiveNumber);
  mission->footer("Prints `result: reached|collided|timeout`, time, path length and landing_error_m, then the\n"
                  "junction decisions. Exit 0 when the recording could be read, whatever the result.");
  const Command tracks = add_report_tracks(app);
  const Command gaze = add_report_gaze(app);
  return [o, mission, tracks, gaze]() -> int {
    if (!mission->parsed()) {
      const int code = tracks();
      return code >= 0 ? code : gaze();
    }
    ReadCounts counts;
    nav::report::MissionLog log = read_mission(o->file, counts);
    nav::report::rebase_times(log);
    if (counts.states == 0) {
      throw usage_error(o->file + ": no vehicle/state messages; record the scenario with vehicle/state, "
                        "nav/diagnostics and vehicle/mission_event (deploy/uav_mission/launch.pbtxt does)");
    }
    const nav::report::MissionSummary s = nav::report::summarize(log, o->land_radius_m);
    std::cout << nav::report::format_summary(s, log);
    if (counts.diagnostics == 0) std::cout << "note: no nav/diagnostics in the recording (no goal, no decisions)\n";
    if (counts.undecodable > 0) std::cout << "note: " << counts.undecodable << " messages could not be decoded (skipped)\n";
    if (!o->out.empty()) {
      config::WorldConfig world_cfg;
      config::LoadedConfig loaded;
      if (!o->world.empty()) config::load(o->world, {}, &world_cfg, &loaded);
      const world::World world(world_cfg);
      viz::write_png(o->out, nav::report::draw_mission_map(log, s, world));
      std::cout << "picture: " << o->out << "\n";
    }
    return 0;
  };
}

}  // namespace argus::cli
