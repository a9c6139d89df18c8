#include "services/camera_source/node.hpp"

#include <cmath>
#include <sstream>

#include "common/app/service_cli.hpp"
#include "common/convert/geometry.hpp"
#include "common/convert/image.hpp"
#include "common/core/geometry.hpp"
#include "common/core/log.hpp"
#include "common/core/time.hpp"
#include "common/dds/qos_profiles.hpp"
#include "common/dds/topics.hpp"
#include "services/vehicle_dynamics/core/head_plant.hpp"

namespace argus::camera {

std::string camera_info_topic_for(const config::CameraSourceConfig& cfg) {
  if (!cfg.camera_info_topic().empty()) return cfg.camera_info_topic();
  return topics::camera_info_sibling(cfg.image_topic());
}

DrivenBy driven_by(const config::CameraSourceConfig& cfg) {
  const auto spec = parse_source_spec(cfg.source());
  if (is_head_driven(spec)) return DrivenBy::kHeadEyes;
  if (is_state_driven(spec)) return DrivenBy::kVehicleState;
  if (spec.kind == SourceSpec::Kind::kSynthetic && spec.argument == "plaza_wide" &&
      !cfg.clock_head_state_topic().empty()) {
    return DrivenBy::kHeadClock;
  }
  return DrivenBy::kNone;
}

SourceParams source_params(const config::CameraSourceConfig& cfg) {
  SourceParams p;
  p.max_consecutive_failures = static_cast<int>(cfg.max_consecutive_failures());
  const auto& t = cfg.moving_texture();
  p.moving_texture.width_px = static_cast<int>(t.width_px());
  p.moving_texture.height_px = static_cast<int>(t.height_px());
  p.moving_texture.seed = t.seed();
  p.moving_texture.vx_px_per_frame = t.vx_px_per_frame();
  p.moving_texture.vy_px_per_frame = t.vy_px_per_frame();
  p.moving_texture.rotation_rad_per_frame = geometry::deg_to_rad(t.rotation_deg_per_frame());
  p.moving_texture.scale_per_frame = t.scale_per_frame();
  p.moving_texture.noise_stddev = t.noise_stddev();
  p.moving_texture.colour = t.colour();
  // Synthetic world scenes: the world, the camera and its mount (defaults per scene).
  const auto spec = parse_source_spec(cfg.source());
  const bool plaza = spec.kind == SourceSpec::Kind::kSynthetic && spec.argument == "plaza_wide";
  p.world_view.world = cfg.world();
  if ((plaza || is_head_driven(spec)) && !cfg.world().has_scene()) p.world_view.world.set_scene(config::WorldConfig::PLAZA);
  const auto& c = cfg.world_camera();
  p.world_view.width_px = static_cast<int>(c.width_px());
  p.world_view.height_px = static_cast<int>(c.height_px());
  p.world_view.hfov_rad = geometry::deg_to_rad(cfg.intrinsics().hfov_deg());
  Eigen::Vector3d at(c.x_m(), c.y_m(), c.z_m());
  double yaw = c.yaw_deg(), pitch = c.pitch_down_deg();
  if (plaza && !cfg.has_world_camera()) {
    // Over the south wall, looking north and down at the plaza (seed 001's wide camera).
    at = {0, -22, 8};
    yaw = 90;
    pitch = 25;
  }
  p.world_view.T_ref_camera = world::camera_pose(at, geometry::deg_to_rad(yaw), geometry::deg_to_rad(pitch),
                                                 geometry::deg_to_rad(c.roll_deg()));
  p.rate_hz = cfg.rate_hz();
  return p;
}

FrameFormat frame_format(const config::CameraSourceConfig& cfg) {
  FrameFormat f;
  f.width_px = static_cast<int>(cfg.output().width_px());
  f.height_px = static_cast<int>(cfg.output().height_px());
  switch (cfg.output().encoding()) {
    case config::CameraSourceConfig::Output::BGR8: f.encoding = Encoding::kBgr8; break;
    case config::CameraSourceConfig::Output::RGB8: f.encoding = Encoding::kRgb8; break;
    case config::CameraSourceConfig::Output::MONO8: f.encoding = Encoding::kMono8; break;
    default: f.encoding = Encoding::kKeep; break;
  }
  return f;
}

IntrinsicsParams intrinsics_params(const config::CameraSourceConfig& cfg) {
  const auto& k = cfg.intrinsics();
  IntrinsicsParams p;
  p.hfov_rad = geometry::deg_to_rad(k.hfov_deg());
  p.fx_px = k.fx_px();
  p.fy_px = k.fy_px();
  p.cx_px = k.cx_px();
  p.cy_px = k.cy_px();
  for (int i = 0; i < k.distortion_size() && i < 5; ++i) {
    p.distortion[static_cast<size_t>(i)] = k.distortion(i);
  }
  return p;
}

std::string format_summary(const std::string& binary, const RunSummary& s) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(1);
  out << binary << ": published " << s.published << " frames";
  if (!s.last_format.empty()) out << " (" << s.last_format << ")";
  out << " in " << s.elapsed_s << " s";
  if (s.elapsed_s > 0) out << " (" << static_cast<double>(s.published) / s.elapsed_s << " Hz)";
  out << ", " << s.failed << " failed to decode";
  if (s.late > 0) out << ", " << s.late << " late";
  if (s.loops > 0) out << ", " << s.loops << " loops";
  if (s.clock_steps > 0) out << ", " << s.clock_steps << " steps of the wall clock (stamps jump with them)";
  if (s.announced && s.loops == 0) {
    const int64_t seen = static_cast<int64_t>(s.published + s.failed);
    if (!s.ended_by_signal && seen < *s.announced) {
      out << ", stream ended after " << seen << " of " << *s.announced << " announced frames";
    }
  }
  if (s.ended_by_signal) out << ", stopped by signal";
  return out.str();
}

CameraNode::CameraNode(const config::CameraSourceConfig& cfg, uint32_t domain_id,
                       app::ShutdownSignal& shutdown)
    : cfg_(cfg),
      shutdown_(shutdown),
      // The source first: a missing file is reported before any DDS entity exists.
      driven_by_(driven_by(cfg)),
      source_(driven_by_ != DrivenBy::kNone ? nullptr
                                            : open_source(parse_source_spec(cfg.source()), source_params(cfg))),
      driven_(driven_by_ != DrivenBy::kNone ? std::make_unique<WorldView>(source_params(cfg).world_view) : nullptr),
      eyes_(driven_by_ == DrivenBy::kHeadEyes ? std::make_unique<EyeRenderer>(eye_optics(cfg)) : nullptr),
      format_(frame_format(cfg)),
      intrinsics_(intrinsics_params(cfg)),
      participant_(app::participant_options(cfg.dds(), domain_id, cfg.name())),
      status_(participant_, cfg.name(), cfg.dds().status_period_s()),
      image_writer_(participant_, cfg.image_topic(), cfg.qos_profile()),
      info_writer_(participant_, camera_info_topic_for(cfg), cfg.qos_profile()),
      steps_(participant_, cfg.name(), cfg.dds().time_mode() == config::LOCKSTEP) {
  std::vector<PersonState> probe;
  // Ground truth of the people: from a fixed world camera (also one paced by head states; the
  // eyes of the head leave it to the wide camera, one publisher per scenario).
  const bool has_people = (source_ && source_->people_of_last_frame(probe)) || driven_by_ == DrivenBy::kHeadClock;
  // Lockstep: every frame's truth reaches the recorder (the report compares by stamp).
  const auto truth_qos = cfg.dds().time_mode() == config::LOCKSTEP ? qos::kLossless : qos::kStateStream;
  if (has_people) {
    people_writer_ =
        std::make_unique<dds::Writer<msg::PeopleTruthPubSubType>>(participant_, topics::kTruthPeople, truth_qos);
  }
  if (has_people && cfg.world().target_id() != 0) {
    target_writer_ =
        std::make_unique<dds::Writer<msg::TargetTruthPubSubType>>(participant_, topics::kTruthTarget, truth_qos);
  }
  if (driven_) {
    const bool lockstep = cfg.dds().time_mode() == config::LOCKSTEP;
    // Lockstep: every state, in order. Real time: the latest (a slow renderer skips states).
    const auto qos = lockstep ? qos::kLossless : qos::kStateStream;
    const dds::ReaderOptions depth{lockstep ? 4096u : 2u};
    if (driven_by_ == DrivenBy::kHeadClock) {
      head_reader_ = std::make_unique<dds::Reader<msg::HeadStatePubSubType>>(
          participant_, cfg.clock_head_state_topic(), qos, depth);
    } else if (driven_by_ == DrivenBy::kHeadEyes) {
      head_reader_ = std::make_unique<dds::Reader<msg::HeadStatePubSubType>>(
          participant_, cfg.stereo_head().head_state_topic(), qos, depth);
      const std::string& right = cfg.stereo_head().right_image_topic();
      right_image_writer_ = std::make_unique<dds::Writer<msg::ImagePubSubType>>(participant_, right, cfg.qos_profile());
      right_info_writer_ = std::make_unique<dds::Writer<msg::CameraInfoPubSubType>>(
          participant_, topics::camera_info_sibling(right), cfg.qos_profile());
    } else {
      state_reader_ = std::make_unique<dds::Reader<msg::VehicleStatePubSubType>>(participant_, cfg.state_topic(),
                                                                                 qos, depth);
    }
  }
  const std::string frame_id = cfg.frame_id().empty() ? cfg.name() : cfg.frame_id();
  image_msg_.header().frame_id(frame_id);
  const bool eyes = driven_by_ == DrivenBy::kHeadEyes;
  info_msg_.header().frame_id(eyes ? frame_id + "/left" : frame_id);
  right_info_msg_.header().frame_id(frame_id + "/right");
  const auto& p = cfg.pose();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = geometry::quaternion_from_rpy(geometry::deg_to_rad(p.roll_deg()),
                                             geometry::deg_to_rad(p.pitch_deg()),
                                             geometry::deg_to_rad(p.yaw_deg()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.x_m(), p.y_m(), p.z_m());
  info_msg_.T_world_camera(convert::to_msg(T));
  ARGUS_INFO("source: " << (source_        ? source_->describe()
                            : eyes ? "synthetic world seen by the head's eyes, from the head state on '" +
                                         cfg.stereo_head().head_state_topic() + "'"
                            : head_reader_ ? "synthetic world from a fixed camera, one frame per head state on '" +
                                                 cfg.clock_head_state_topic() + "'"
                                           : "synthetic world from the vehicle state on '" + cfg.state_topic() + "'"));
  std::ostringstream rate;
  if (cfg.rate_hz() > 0) rate << cfg.rate_hz() << " Hz";
  else rate << "as fast as possible";
  ARGUS_INFO("publishing on '" << cfg.image_topic() << "' and '" << camera_info_topic_for(cfg)
                               << "', domain " << domain_id << ", " << rate.str());
}

uint32_t CameraNode::publish(const cv::Mat& frame, const std::string& encoding, int64_t stamp, int eye,
                             const world::PinholeCamera* pinhole) {
  // One stamp for the pair: consumers match CameraInfo to Image by exact stamp.
  image_msg_.header().stamp_ns(stamp);
  image_msg_.header().seq(seq_);
  image_msg_.header().frame_id(eye == 0 ? info_msg_.header().frame_id() : right_info_msg_.header().frame_id());
  convert::to_msg(frame, encoding, image_msg_);

  msg::CameraInfo& info = eye == 0 ? info_msg_ : right_info_msg_;
  info.header().stamp_ns(stamp);
  info.header().seq(seq_);
  if (pinhole != nullptr) {
    info.width_px(static_cast<uint32_t>(frame.cols));
    info.height_px(static_cast<uint32_t>(frame.rows));
    info.fx_px(pinhole->fx_px);
    info.fy_px(pinhole->fy_px);
    info.cx_px(pinhole->cx_px);
    info.cy_px(pinhole->cy_px);
  } else if (info.width_px() != static_cast<uint32_t>(frame.cols) ||
             info.height_px() != static_cast<uint32_t>(frame.rows)) {
    const Intrinsics k = make_intrinsics(intrinsics_, frame.cols, frame.rows);
    info.width_px(static_cast<uint32_t>(frame.cols));
    info.height_px(static_cast<uint32_t>(frame.rows));
    info.fx_px(k.fx_px);
    info.fy_px(k.fy_px);
    info.cx_px(k.cx_px);
    info.cy_px(k.cy_px);
    info.distortion(k.distortion);
  }
  auto& image_writer = eye == 0 ? image_writer_ : *right_image_writer_;
  auto& info_writer = eye == 0 ? info_writer_ : *right_info_writer_;
  uint32_t written = 0;
  if (image_writer.write(image_msg_)) {
    ++written;
  } else {
    ARGUS_WARN("image " << seq_ << " could not be written on '" << image_writer.topic_name() << "'");
  }
  if (info_writer.write(info)) {
    ++written;
  } else {
    ARGUS_WARN("camera_info " << seq_ << " could not be written on '" << info_writer.topic_name() << "'");
  }
  status_.add_out(written);
  return written;
}

bool CameraNode::next_driven(DrivenViews& v) {
  if (driven_by_ == DrivenBy::kHeadClock) {
    msg::HeadState head;
    if (!head_reader_->take(head, nullptr, std::chrono::milliseconds(100))) return false;
    v.stamp_ns = head.header().stamp_ns();
    v.seq = head.header().seq();
    v.count = 1;
    v.T_world_camera[0] = driven_->T_world_camera(Eigen::Isometry3d::Identity());
    v.pinhole[0] = driven_->camera();
    return true;
  }
  if (head_reader_) {
    msg::HeadState head;
    if (!head_reader_->take(head, nullptr, std::chrono::milliseconds(100))) return false;
    v.stamp_ns = head.header().stamp_ns();
    v.seq = head.header().seq();
    v.count = 2;
    v.T_world_camera[0] = convert::from_msg(head.T_world_left_camera());
    v.T_world_camera[1] = convert::from_msg(head.T_world_right_camera());
    // The lens sets the field of view, the exposure and the focus (eye_optics.hpp). A NaN or
    // non-positive setting makes a frame the renderer or the lens refuses (a failed frame).
    v.lens.zoom_mm = head.zoom_mm();
    v.lens.aperture_f_number = head.aperture_f();
    v.lens.focus_dioptre = dynamics::focus_dioptre_of_distance(head.focus_m());
    v.pinhole[0] = v.pinhole[1] = eye_camera(eyes_->optics(), v.lens.zoom_mm);
    return true;
  }
  msg::VehicleState state;
  if (!state_reader_->take(state, nullptr, std::chrono::milliseconds(100))) return false;
  v.stamp_ns = state.header().stamp_ns();
  v.seq = state.header().seq();
  v.count = 1;
  v.T_world_camera[0] = driven_->T_world_camera(convert::from_msg(state.T_world_body()));
  v.pinhole[0] = driven_->camera();
  return true;
}

uint32_t CameraNode::publish_truth(int64_t stamp, double t_s) {
  if (!people_writer_) return 0;
  if (source_) {
    if (!source_->people_of_last_frame(people_)) return 0;
  } else {
    people_.clear();
    if (driven_->world().people_at(t_s, movers_) != world::Status::kOk) return 0;
    for (const auto& m : movers_) {
      people_.push_back({m.id, m.position_m.x(), m.position_m.y(), m.position_m.z(), m.velocity_mps.x(),
                         m.velocity_mps.y(), m.velocity_mps.z()});
    }
  }
  uint32_t written = 0;
  people_msg_.header().stamp_ns(stamp);
  people_msg_.header().seq(seq_);
  people_msg_.header().frame_id("world");
  people_msg_.people().clear();
  for (const auto& p : people_) {
    msg::PersonTruth t;
    t.id(p.id);
    t.position_m().x(p.x_m);
    t.position_m().y(p.y_m);
    t.position_m().z(p.z_m);
    t.velocity_mps().x(p.vx_mps);
    t.velocity_mps().y(p.vy_mps);
    t.velocity_mps().z(p.vz_mps);
    if (target_writer_ && p.id == cfg_.world().target_id()) {
      target_msg_.header() = people_msg_.header();
      target_msg_.id(p.id);
      target_msg_.position_m(t.position_m());
      target_msg_.velocity_mps(t.velocity_mps());
      if (target_writer_->write(target_msg_)) {
        status_.add_out();
        ++written;
      }
    }
    if (people_msg_.people().size() < 256) people_msg_.people().push_back(t);  // the IDL bound
  }
  if (people_writer_->write(people_msg_)) {
    status_.add_out();
    ++written;
  }
  return written;
}

RunSummary CameraNode::run_driven() {
  RunSummary s;
  const bool lockstep = cfg_.dds().time_mode() == config::LOCKSTEP;
  if (cfg_.wait_for_subscribers() > 0) {
    // Before READY: a lockstep master starts on READY, and the first frame must find them
    // (on both eyes' images when there are two).
    const int want = static_cast<int>(cfg_.wait_for_subscribers());
    ARGUS_INFO("waiting for " << want << " subscriber(s) on '" << cfg_.image_topic() << "'"
                              << (right_image_writer_ ? " and on the right eye's" : ""));
    while (!shutdown_.requested() && !(image_writer_.wait_for_matched(want, std::chrono::milliseconds(100)) &&
                                       (!right_image_writer_ || right_image_writer_->matched() >= want))) {
    }
  }
  status_.set_state(msg::SERVICE_READY, head_reader_ ? "waiting for head states" : "waiting for vehicle states");
  const bool eyes = driven_by_ == DrivenBy::kHeadEyes;
  const auto start = std::chrono::steady_clock::now();
  DrivenViews views;
  cv::Mat raw, formatted;
  bool running = false;
  bool announced_limit = false;
  while (!shutdown_.requested()) {
    const bool limit_reached = cfg_.max_frames() > 0 && s.published >= cfg_.max_frames();
    // In lockstep the master waits for this service's every step: past max_frames it keeps
    // answering (no frames) instead of leaving the simulation hung.
    if (limit_reached && !lockstep) break;
    if (!next_driven(views)) continue;
    status_.add_in();
    if (!running) {
      status_.set_state(msg::SERVICE_RUNNING, eyes           ? "rendering the eyes from head states"
                                              : head_reader_ ? "rendering the plaza at each head state"
                                                           : "rendering from vehicle states");
      running = true;
    }
    if (limit_reached) {
      if (!announced_limit) {
        ARGUS_INFO("max_frames (" << cfg_.max_frames() << ") reached; answering the lockstep master without frames");
        announced_limit = true;
      }
      steps_.done(views.stamp_ns, 0);
      continue;
    }
    // The frame shows the world as the state has it, and carries the state's stamp.
    const double t_s = time::ns_to_s(views.stamp_ns);
    uint32_t outputs = 0;
    bool ok = true;
    for (int eye = 0; eye < views.count && ok; ++eye) {
      std::string error;
      if (eyes) {
        const world::Status st = eyes_->render(driven_->renderer(), views.T_world_camera[eye], views.lens, t_s, raw);
        if (st != world::Status::kOk) error = "cannot render the eye: " + std::string(world::to_string(st));
      } else {
        (void)driven_->render_camera(views.T_world_camera[eye], views.pinhole[eye], t_s, raw, &error);
      }
      if (!error.empty()) {
        ARGUS_WARN("state " << views.seq << ": " << error);
        ok = false;
        break;
      }
      std::string encoding;
      try {
        encoding = format_frame(raw, format_, formatted);
      } catch (const cv::Exception& e) {
        ARGUS_WARN("state " << views.seq << ": the frame cannot be converted: " << e.what());
        ok = false;
        break;
      }
      (eye == 0 ? info_msg_ : right_info_msg_).T_world_camera(convert::to_msg(views.T_world_camera[eye]));
      outputs += publish(formatted, encoding, views.stamp_ns, eye, eyes ? &views.pinhole[eye] : nullptr);
      if (s.last_format.empty()) {
        s.last_format = std::to_string(formatted.cols) + "x" + std::to_string(formatted.rows) + " " + encoding;
      }
    }
    if (ok) {
      if (driven_by_ == DrivenBy::kHeadClock) outputs += publish_truth(views.stamp_ns, t_s);
      ++s.published;
      ++seq_;
    } else {
      ++s.failed;
      status_.add_input_error();
    }
    steps_.done(views.stamp_ns, outputs);  // also after a failure: the master must not wait for it
  }
  s.ended_by_signal = shutdown_.signal_number() != 0;
  s.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  status_.set_state(msg::SERVICE_STOPPING, s.ended_by_signal ? "stop signal" : "done");
  image_writer_.wait_for_acknowledgments(std::chrono::milliseconds(500));
  info_writer_.wait_for_acknowledgments(std::chrono::milliseconds(500));
  if (right_image_writer_) {
    right_image_writer_->wait_for_acknowledgments(std::chrono::milliseconds(500));
    right_info_writer_->wait_for_acknowledgments(std::chrono::milliseconds(500));
  }
  return s;
}

RunSummary CameraNode::run() {
  if (driven_) return run_driven();
  RunSummary s;
  s.announced = source_->announced_frames();
  status_.set_state(msg::SERVICE_READY, "writers created");
  if (cfg_.wait_for_subscribers() > 0) {
    const int want = static_cast<int>(cfg_.wait_for_subscribers());
    ARGUS_INFO("waiting for " << want << " subscriber(s) on '" << cfg_.image_topic() << "'");
    while (!shutdown_.requested() &&
           !image_writer_.wait_for_matched(want, std::chrono::milliseconds(100))) {
    }
  }
  status_.set_state(msg::SERVICE_RUNNING, "publishing " + source_->describe());

  const int64_t period = time::period_ns(cfg_.rate_hz());
  const auto start = std::chrono::steady_clock::now();
  auto deadline = start;
  cv::Mat raw, formatted;
  bool warned_failures = false;
  while (!shutdown_.requested()) {
    if (cfg_.max_frames() > 0 && s.published >= cfg_.max_frames()) break;
    const ReadResult r = source_->read(raw);
    if (r == ReadResult::kEnd) {
      if (cfg_.loop() && s.published > 0 && source_->rewind()) {
        ++s.loops;
        continue;
      }
      break;
    }
    if (r == ReadResult::kFailed) {
      ++s.failed;
      status_.add_input_error();
      if (!warned_failures) {
        ARGUS_WARN("a frame failed to decode and was skipped (further ones are counted)");
        warned_failures = true;
        status_.set_state(msg::SERVICE_DEGRADED, "frames fail to decode");
      }
      continue;
    }
    std::string encoding;
    try {
      encoding = format_frame(raw, format_, formatted);
    } catch (const cv::Exception& e) {
      ++s.failed;
      status_.add_input_error();
      ARGUS_WARN("frame " << (s.published + s.failed) << " cannot be converted: " << e.what());
      continue;
    }
    if (period > 0) {
      if (shutdown_.wait_until(deadline)) break;
      deadline += std::chrono::nanoseconds(period);
      const auto now = std::chrono::steady_clock::now();
      if (now > deadline) {
        // More than a period behind: count it and restart the schedule rather than burst.
        ++s.late;
        deadline = now;
      }
    }
    const int64_t stamp = status_.wall_stamp(wall_clock_);
    publish(formatted, encoding, stamp);
    // Ground truth of synthetic world scenes, with the frame's stamp (exact-stamp matching).
    (void)publish_truth(stamp, 0.0);
    ++seq_;
    status_.add_in();
    ++s.published;
    if (s.published == 1 && cfg_.wait_for_subscribers() > 0) {
      // The writer may see the match before the reader does (notes: 15-110 ms apart); frames
      // sent in between would be overwritten in the keep-last history before the reader
      // asks for them. Hold until the first frame is acknowledged, then stream.
      if (!image_writer_.wait_for_acknowledgments(std::chrono::milliseconds(5000))) {
        ARGUS_WARN("the first frame was not acknowledged within 5 s; streaming anyway");
      }
    }
    if (s.last_format.empty()) {
      s.last_format = std::to_string(formatted.cols) + "x" + std::to_string(formatted.rows) +
                      " " + encoding;
    }
  }
  s.ended_by_signal = shutdown_.signal_number() != 0;
  s.clock_steps = status_.clock_steps();
  s.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  status_.set_state(msg::SERVICE_STOPPING, s.ended_by_signal ? "stop signal" : "end of stream");
  // Let reliable readers fetch the last frames before the writers go away.
  image_writer_.wait_for_acknowledgments(std::chrono::milliseconds(500));
  info_writer_.wait_for_acknowledgments(std::chrono::milliseconds(500));
  return s;
}

}  // namespace argus::camera
