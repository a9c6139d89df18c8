# vehicle_dynamics: simulation of the physical plants (seed 002 quadrotor, seed 000/001 head).

# Pure models: quadrotor ODEs + RK4, flight controller, head plant + lens, collision query,
# lockstep simulator. No DDS, no config files, no clock.
add_library(dynamics_core STATIC
  core/quadrotor_model.cpp
  core/pid.cpp
  core/quadrotor_controller.cpp
  core/collision_world.cpp
  core/quadrotor_sim.cpp
  core/head_plant.cpp
  core/simulator.cpp)
target_include_directories(dynamics_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(dynamics_core PUBLIC argus_core Eigen3::Eigen)
argus_warnings(dynamics_core)

# The synthetic world (common/world) as the collision world of the core. No DDS: the
# navigator's in-process closed loop uses it too.
add_library(dynamics_world STATIC world_collision.cpp)
target_link_libraries(dynamics_world PUBLIC dynamics_core argus_world)
argus_warnings(dynamics_world)

# The DDS node and argus-dynamics.
add_library(dynamics_node STATIC node.cpp)
target_link_libraries(dynamics_node PUBLIC dynamics_world argus_kinematics argus_app argus_dds argus_convert argus_config)
argus_warnings(dynamics_node)

add_executable(argus-dynamics main.cpp)
target_link_libraries(argus-dynamics PRIVATE dynamics_node)
argus_warnings(argus-dynamics)
install(TARGETS argus-dynamics RUNTIME DESTINATION bin)

if(ARGUS_BUILD_TESTS)
  add_subdirectory(test)
endif()
