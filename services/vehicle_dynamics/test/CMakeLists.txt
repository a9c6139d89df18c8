argus_add_gtest(NAME dynamics_test
  SOURCES
    quadrotor_model_test.cpp
    quadrotor_controller_test.cpp
    head_plant_test.cpp
    simulator_test.cpp
  LIBS dynamics_core
  LABELS unit)

# The world adapter (common/world → collision world), movers included.
argus_add_gtest(NAME dynamics_world_test
  SOURCES world_collision_test.cpp
  LIBS dynamics_world
  LABELS unit)
