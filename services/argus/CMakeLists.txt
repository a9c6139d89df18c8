# `argus`: the command people type. A thin front; each subcommand calls a library.
add_executable(argus main.cpp launch_command.cpp topic_command.cpp bag_command.cpp flow_command.cpp kinematics_command.cpp report_command.cpp
  report_tracks_command.cpp report_gaze_command.cpp experiment_command.cpp calibrate_command.cpp monitor_command.cpp)
target_link_libraries(argus PRIVATE argus_launch argus_introspect argus_record argus_record_export argus_record_reader argus_app argus_vision argus_kinematics_config argus_viz nav_report
  surveillance_report surveillance_config surveillance_wire gaze_report gaze_recording gaze_experiment gaze_lens_calibration gaze_wire argus_convert argus_msgs)
argus_warnings(argus)
install(TARGETS argus RUNTIME DESTINATION bin)
