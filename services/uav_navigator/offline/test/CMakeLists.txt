# Closed-loop missions. The default suite (label unit) flies two goals and the determinism
# check; the remaining goals of goals.hpp are in the same binary under ClosedLoopSlow.* —
# run them with --gtest_filter='ClosedLoopSlow.*' (ctest label slow).
argus_add_gtest(NAME nav_closed_loop_test
  SOURCES closed_loop_test.cpp
  LIBS nav_closed_loop
  LABELS unit)

# The egomotion_sensors strategy (seed 000) in the obstacle course: one flight to the goal and
# the determinism check (about 45 s in RelWithDebInfo).
argus_add_gtest(NAME nav_ego_closed_loop_test
  SOURCES ego_closed_loop_test.cpp
  LIBS nav_closed_loop
  LABELS unit)
