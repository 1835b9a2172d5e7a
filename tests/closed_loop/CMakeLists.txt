# Closed-loop tests: the real sim, service and mission runner over DDS loopback, lock-step.
# Each runs one mission through clients/demo/demo.py and checks its summary.
# (Added with QUADMPC_WITH_DDS and QUADMPC_WITH_SIM: every program they run is built.)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

function(quadmpc_closed_loop_test name mission)
  add_test(NAME closed_loop.${name}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_mission_test.py
            --build ${PROJECT_BINARY_DIR} --mission ${mission} ${ARGN}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(closed_loop.${name} PROPERTIES LABELS "closed_loop;loopback" TIMEOUT 600)
endfunction()

quadmpc_closed_loop_test(stand_hold missions/test_stand_hold.yaml --max-tilt-deg 3 --height 0.28 0.02)

quadmpc_closed_loop_test(trot_in_place missions/test_trot_in_place.yaml)
# Touchdown forces: with the force ramp (gains.touchdown_force_ramp 0.01 s) the rear feet's
# peaks are 127-131 N and their medians 115-116 N; without it 140-141 N and 128-131 N. The
# median separates the two robustly; the highest of 36 touchdowns moves by a few newtons
# with last-bit changes of the run, so its bound sits half-way.
quadmpc_closed_loop_test(trot_forward missions/test_trot_forward.yaml --track vx 0.5 0.10
  --max-touchdown-force 136 --max-touchdown-median 122)
# Over a 2 cm platform (sim: tests/closed_loop/data/platform_2cm.yaml): stepping up, the
# feet land early, and the contact estimate ends their swings (0 early touchdowns on flat
# ground, 9 here). (Late ones are not checked: on flat ground too the swing lands 10-20 ms
# after its planned touchdown, ~100 counted in this mission, in ground truth as well.)
# The estimator's foot-height measurement assumes flat ground: on the platform its height
# is off by up to 2 cm (about 1 cm RMS); its xy drift is 0.3-0.4 % (the default bound).
quadmpc_closed_loop_test(trot_platform missions/test_trot_forward.yaml --tag test_trot_platform
  --sim-config tests/closed_loop/data/platform_2cm.yaml --track vx 0.5 0.10
  --min-contacts early 4 --estimation-bound height_rms_error 0.015)
quadmpc_closed_loop_test(trot_forward_riccati_ipm missions/test_trot_forward.yaml
  --formulation sparse_stance --solver riccati_ipm --track vx 0.5 0.10)
quadmpc_closed_loop_test(turn missions/test_turn.yaml --track yaw_rate 1.0 0.15)
quadmpc_closed_loop_test(sidestep missions/test_sidestep.yaml --track vy 0.3 0.15)
quadmpc_closed_loop_test(gait_sequence missions/test_gait_sequence.yaml --max-tilt-deg 14)
quadmpc_closed_loop_test(bound missions/test_bound.yaml --max-tilt-deg 13)
quadmpc_closed_loop_test(pace_periods missions/test_pace_periods.yaml)
quadmpc_closed_loop_test(push missions/test_push.yaml)
quadmpc_closed_loop_test(trot_fast missions/test_trot_fast.yaml --track vx 1.5 0.10)
quadmpc_closed_loop_test(push_strong missions/test_push_strong.yaml)
# Issue 20: a 30 N·s forward push at 0.5 m/s (2.2 m/s of sudden speed); with the trot
# period 0.36 s the trot fell 0.6 s after it; at 0.28 s its max roll is 7 deg, pitch 8.
quadmpc_closed_loop_test(push_forward missions/test_push_forward.yaml --max-tilt-deg 25)
# Issue 20's weakest cells (./quadmpc sweep): the gallop fell 0.3 s after it started at
# every speed, the pronk fell forward and rolled up in place. The pronk is held to the
# issue's goals (10 deg, height within 2 cm, speed within 10 %); the gallop to no fall and
# the speed, its attitude to 20 deg (at 1.0 m/s its pitch is 16.8 deg, the goal 15).
quadmpc_closed_loop_test(pronk missions/test_pronk.yaml --track vx 0.5 0.10 --max-tilt-deg 10
  --height 0.28 0.02)
quadmpc_closed_loop_test(gallop missions/test_gallop.yaml --track vx 1.0 0.10 --max-tilt-deg 20
  --height 0.28 0.02)

# The estimate judged by the walking (issue 16): trot_forward lock-step on the ground truth
# and on the sensors (the default sensor model), the sensors run's vx and height RMS
# tracking errors within 1.25 x the ground-truth run's + a floor (0.005 m/s, 0.5 mm). It
# fails with a sim sensor_delay of 7 periods (14 ms; the estimator expects 2): vx RMS
# 1.39 x, height 1.64 x. bench/estimation/tracking.py measures every mission above so.
add_test(NAME closed_loop.estimation_vs_truth
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/estimation_vs_truth_test.py
          --build ${PROJECT_BINARY_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(closed_loop.estimation_vs_truth PROPERTIES LABELS "closed_loop;loopback"
  TIMEOUT 600)

# Real time: the sim on the wall clock, the MPC on a worker thread, the demo's real-time
# scheduling (SCHED_FIFO 80, mlockall; the recorder at 50). Where that is permitted, two
# CPU hogs run beside it and it must hold: no fall, tracking within 20 %, SCHED_FIFO in
# force, at most 5 % of the states unanswered (README, Real time: 0.03-0.24 % in 60 s runs
# beside two hogs). Where it is not, no hogs (the default scheduler beside two hogs fell
# in 5 of 6 60 s runs) and at most 20 %. Serial: the hogs must not slow the other tests.
quadmpc_closed_loop_test(trot_realtime missions/test_trot_realtime.yaml --realtime
  --max-unanswered-percent 20 --hogs 2 --rt-max-unanswered-percent 5 --track vx 1.0 0.20)
set_tests_properties(closed_loop.trot_realtime PROPERTIES RUN_SERIAL TRUE)

# Through the robot bridge: the sim plays an A1 on loopback UDP (legged_sdk 3.3 low level),
# quadmpc-bridge (safety layer) between it and the service, in real time. The same mission
# and bounds as trot_realtime, tracking within 25 %; prints the latency at the robot
# (LowState sent -> the LowCmd answering it) and in the bridge. The bridge's defaults (20 ms
# staleness, quick resume within 0.25 s) and the demo's real-time scheduling: beside two
# CPU hogs that held 3 of 3 runs up (docs/robots.md), where 20 ms with a soft start after
# every trip dropped 2 of 3.
quadmpc_closed_loop_test(trot_via_a1_udp missions/test_trot_realtime.yaml --via a1-udp
  --tag test_trot_via_a1_udp --max-unanswered-percent 20 --track vx 1.0 0.25)
# The same through Unitree's low-level DDS contract (rt/lowstate, rt/lowcmd, CRC checked
# by the fake robot as unitree_sdk2 computes it).
quadmpc_closed_loop_test(trot_via_unitree_dds missions/test_trot_realtime.yaml --via unitree-dds
  --tag test_trot_via_unitree_dds --max-unanswered-percent 20 --track vx 1.0 0.25)
# Both under the secure profile (issue 21), material made for the run: the lock-step trot,
# every program with its own identity; and the trot through the bridge with the `bridge`
# identity on our side while its robot side (rt/lowstate, rt/lowcmd, here the sim playing
# a Go2) stays plain DDS, as a Go2's firmware speaks no DDS Security.
quadmpc_closed_loop_test(trot_forward_secure missions/test_trot_forward.yaml --profile secure
  --tag test_trot_forward_secure --track vx 0.5 0.10)
quadmpc_closed_loop_test(trot_via_unitree_dds_secure missions/test_trot_realtime.yaml
  --via unitree-dds --profile secure --tag test_trot_via_unitree_dds_secure
  --max-unanswered-percent 20 --track vx 1.0 0.25)
set_tests_properties(closed_loop.trot_forward_secure closed_loop.trot_via_unitree_dds_secure
  PROPERTIES LABELS "closed_loop;loopback;security")
# The demo mission direct, via a1-udp and via unitree-dds, one after the other in real
# time (each on a domain of its own): each bridge run's tracking errors within 1.25 x
# the direct run's plus a floor (the script says which); prints the latency at the robot.
# Staleness 0.25 s, the direct path's own (the sim's motor watchdog): with 0.1 s one
# service stall beside other agents' load damped the 1 m/s trot until it fell.
add_test(NAME closed_loop.bridge_vs_direct
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bridge_vs_direct_test.py
          --build ${PROJECT_BINARY_DIR} --bridge-arg=--staleness-timeout=0.25
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(closed_loop.bridge_vs_direct PROPERTIES LABELS "closed_loop;loopback" TIMEOUT 900)

# The service survives a sim restart mid-run: damps on the silence, sees the new sim_session,
# stands the new robot up.
add_test(NAME closed_loop.sim_restart
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/sim_restart_test.py --build ${PROJECT_BINARY_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(closed_loop.sim_restart PROPERTIES LABELS "closed_loop;loopback" TIMEOUT 600)

# Lock-step reproducibility: the same mission twice gives the same log, row by row, with
# no state lost, while two CPU hogs keep the machine busier than its cores. Serial: the
# hogs must not slow the other tests.
add_test(NAME closed_loop.reproducibility
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/reproducibility_test.py --build ${PROJECT_BINARY_DIR}
          --hogs 2
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(closed_loop.reproducibility PROPERTIES LABELS "closed_loop;loopback" TIMEOUT 900
  RUN_SERIAL TRUE)

# Lossy transport: every participant drops 5 % of the DATA messages it sends. DDS repairs
# them (10 ms heartbeats) and the sim republishes an unanswered state, so the lock-step
# run still misses no command and walks as commanded.
quadmpc_closed_loop_test(trot_forward_lossy missions/test_trot_forward.yaml
  --tag test_trot_forward-lossy --drop-percent 5 --track vx 0.5 0.10)

# The bridge's faults mid-trot (corrupt UDP both ways, out-of-range commands, the service
# killed, the bridge killed), each with its counter or its timing.
add_test(NAME closed_loop.bridge_faults
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bridge_faults_test.py --build ${PROJECT_BINARY_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(closed_loop.bridge_faults PROPERTIES LABELS "closed_loop;loopback;faults" TIMEOUT 300)
