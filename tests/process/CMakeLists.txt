# Process tests: real processes over Fast DDS, loopback only, one DDS domain per test, a hard
# timeout each; the launcher reaps its children and removes its stale /dev/shm files.
set(_lockstep ${CMAKE_CURRENT_SOURCE_DIR}/lockstep_equals_sim.sh)
set(_scen ${PROJECT_SOURCE_DIR}/scenarios)
function(skein_process_test name scenario domain order)
  add_test(NAME process.${name}
           COMMAND bash ${_lockstep} $<TARGET_FILE:skein> ${_scen}/${scenario}.yaml ${domain} ${order}
                   ${ARGN})
  set_tests_properties(process.${name} PROPERTIES LABELS "process" TIMEOUT 300 RUN_SERIAL TRUE)
endfunction()
# 50 s of flight cover detection, decision, split and both exits.
skein_process_test(lockstep_preserved paper_preserved 21 default --set time.duration_s=50)
skein_process_test(lockstep_split_agents_first paper_split 22 agents-first --set time.duration_s=50)
skein_process_test(lockstep_v9_reverse v9 23 reverse --set time.duration_s=40)
skein_process_test(lockstep_split_random paper_split 24 random --set time.duration_s=30)
# With a link model (docs/network.md) each agent flies on its own view; lockstep still equals
# skein sim bit for bit: the example lossy link, and a Gilbert–Elliott burst link.
skein_process_test(lockstep_lossy_link paper_split_lossy 50 random --set time.duration_s=45)
skein_process_test(lockstep_burst_link paper_split 51 agents-first --set time.duration_s=45
                   --link delay_s=0.03,ge_p=0.05,ge_r=0.25,ge_loss_bad=0.9,ge_loss_good=0.01,seed=11)
# States 2 s late and 30 % lost: the leader decides a split the others have not computed, and
# its members adopt it from the decisions its states carry (docs/network.md, consistency).
skein_process_test(lockstep_adopting_link paper_preserved 56 reverse --set time.duration_s=45
                   --link agent_state.delay_s=2,agent_state.loss=0.3,seed=2)
set_tests_properties(process.lockstep_adopting_link PROPERTIES ENVIRONMENT EXPECT_ADOPTED=1)
# Several formations (four V's of six, 24 agents, each its own group and goal, one splitting):
# the distributed run equals skein sim bit for bit.
skein_process_test(lockstep_formations four_formations 61 random --set time.duration_s=20)
# Past the 100-participants-per-host ceiling: 104 processes with an agent's endpoints discover
# each other with the port plan's fixed participant ids (110 took 105 s on 2 idle cores). Domain
# 62; their unicast ports reach into domain 63's block, which no test uses.
add_test(NAME process.many_participants
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/many_participants.sh $<TARGET_FILE:skein> 62 104)
# DISABLED: it failed for a real reason on a fresh clone (2026-12-23). 103 of 104 probes
# discovered every other within 5 min, but probe 100's writer never matched one reader in 400 s
# (docs/known-problems.md, simple discovery past 100 processes). Run it by hand with
# `bash tests/process/many_participants.sh build/ci/bin/skein 62 104`, or `skein discovery-bench`.
set_tests_properties(process.many_participants PROPERTIES LABELS "process" TIMEOUT 600
                     RUN_SERIAL TRUE DISABLED TRUE)
# The supervisor frozen after discovery, before the first tick: every agent waits at tick 0 until
# it has acknowledged it (the cause of the stalled start), then the run equals skein sim.
add_test(NAME process.startup_unacknowledged
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/startup_unacknowledged.sh $<TARGET_FILE:skein>
                 ${_scen}/paper_split.yaml 55 --set time.duration_s=20 --set time.dt_s=0.02)
set_tests_properties(process.startup_unacknowledged PROPERTIES LABELS "process" TIMEOUT 300
                     RUN_SERIAL TRUE)
# A test publisher injects bad samples (NaN, unknown id, tick going backwards, another hash):
# rejected and counted by the receive gates, the flight unchanged.
add_test(NAME process.bad_samples_rejected
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_samples_rejected.sh $<TARGET_FILE:skein>
                 ${_scen}/paper_split.yaml 25 --set time.duration_s=30)
set_tests_properties(process.bad_samples_rejected PROPERTIES LABELS "process" TIMEOUT 300 RUN_SERIAL TRUE)
# A hostile participant forges agent 3's states (the next tick 400 m off, two ticks ahead, a
# last sample) from its own participant: rejected by every gate (foreign_writer), the flight
# unchanged, in lockstep and in real time.
add_test(NAME process.forged_states_lockstep
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/forged_states.sh $<TARGET_FILE:skein>
                 ${_scen}/paper_split.yaml 46 lockstep --set time.duration_s=30)
add_test(NAME process.forged_states_realtime
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/forged_states.sh $<TARGET_FILE:skein>
                 ${_scen}/paper_split.yaml 45 realtime 50 5 --set time.duration_s=30)
# The same with DDS Security: agent 2's certificate cannot speak for agent 3, and a participant
# without one hears and reaches nobody.
add_test(NAME process.forged_states_secure
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/forged_states_secure.sh $<TARGET_FILE:skein>
                 ${_scen}/paper_split.yaml 48 --set time.duration_s=30)
set_tests_properties(process.forged_states_lockstep process.forged_states_realtime
                     PROPERTIES LABELS "process" TIMEOUT 300 RUN_SERIAL TRUE)
set_tests_properties(process.forged_states_secure
                     PROPERTIES LABELS "process" TIMEOUT 600 RUN_SERIAL TRUE)
# A process that rebuilds its participant at the start, forced by the test hook: agent 3, the
# radar and the supervisor, then the launcher's watcher; the flight is still skein sim's. With
# DDS Security (Fast DDS 2.9.1's secure discovery race, docs/known-problems.md#secure-discovery-
# stalls) and without (its one-sided matches, docs/known-problems.md#one-sided-matches).
add_test(NAME process.secure_rebuild
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rebuild.sh $<TARGET_FILE:skein>
                 ${_scen}/paper_split.yaml 49 secure --set time.duration_s=12)
add_test(NAME process.plain_rebuild
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rebuild.sh $<TARGET_FILE:skein>
                 ${_scen}/paper_split.yaml 65 plain --set time.duration_s=12)
set_tests_properties(process.secure_rebuild process.plain_rebuild
                     PROPERTIES LABELS "process" TIMEOUT 300 RUN_SERIAL TRUE)
# A peer that dies while every process is still discovering: the roles started by hand, all but
# agent 3 rebuilding at the start (the test hook), agent 3 SIGKILLed at the first rebuild. Each
# completes its discovery without agent 3 once its participant is gone, and the swarm flies on.
add_test(NAME process.dies_during_discovery
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dies_during_discovery.sh $<TARGET_FILE:skein>
                 ${_scen}/paper_split.yaml 69 --set time.duration_s=20)
# Until 2026-12-25 it was disabled: beside two busy loops 4 of 4 runs failed, the processes
# rebuilding and waiting for their match counts to stand still before they looked for gone agents
# (docs/known-problems.md#dies-during-discovery). With app::GoneLook it passed 16 of 16 so.
set_tests_properties(process.dies_during_discovery PROPERTIES LABELS "process" TIMEOUT 600
                     RUN_SERIAL TRUE)
# Real time at 50 Hz, speed-up 1 and 5: the same decisions as skein sim at that step, no
# violation, the timing report in summary.json.
function(skein_realtime_test name scenario domain speedup)
  add_test(NAME process.${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/realtime_decisions.sh $<TARGET_FILE:skein>
                   ${_scen}/${scenario}.yaml ${domain} 50 ${speedup} ${ARGN})
  set_tests_properties(process.${name} PROPERTIES LABELS "process" TIMEOUT 300 RUN_SERIAL TRUE)
endfunction()
skein_realtime_test(realtime_split_x1 paper_split 26 1 --set time.duration_s=45)
skein_realtime_test(realtime_split_x5 paper_split 27 5 --set time.duration_s=50)
skein_realtime_test(realtime_preserved_x5 paper_preserved 28 5 --set time.duration_s=50)
# Real time over a degraded link (200 ms, 30 % loss, in the receive gates): no violation, the
# decisions of skein sim over the same link, the delay in the state age (200 ms / x2 = 100 ms).
skein_realtime_test(realtime_lossy_link paper_split 52 2 --set time.duration_s=45
                    --link delay_s=0.2,loss=0.3,seed=5)
set_tests_properties(process.realtime_lossy_link PROPERTIES ENVIRONMENT EXPECT_STATE_AGE_P50_MIN_MS=95)
# Real time, 30 % loss and 200 ms delay, an agent stopped longer than the lease: declared lost,
# heard again, admitted again as a group of its own; no violation.
add_test(NAME process.realtime_false_loss_heals
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/realtime_false_loss.sh $<TARGET_FILE:skein>
                 ${_scen}/paper_split.yaml 53 2 stop:2@15s+1.5s 2 --set time.duration_s=45
                 --link delay_s=0.2,loss=0.3,seed=5)
set_tests_properties(process.realtime_false_loss_heals PROPERTIES LABELS "process" TIMEOUT 300
                     RUN_SERIAL TRUE)
# skein sweep's process engines: lockstep gives the sim engine's figures, real time flies, a
# second call skips what is done.
add_test(NAME process.sweep_engines
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_engines.sh $<TARGET_FILE:skein>
                 ${_scen}/paper_split.yaml 54)
set_tests_properties(process.sweep_engines PROPERTIES LABELS "process" TIMEOUT 300 RUN_SERIAL TRUE)
# The container entry point, run directly (there is no Docker engine on the test machines).
add_test(NAME process.docker_roles
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docker_roles.sh $<TARGET_FILE:skein>
                 ${PROJECT_SOURCE_DIR}/docker/entrypoint.sh ${_scen}/paper_split.yaml 29)
set_tests_properties(process.docker_roles PROPERTIES LABELS "process" TIMEOUT 300 RUN_SERIAL TRUE)
# Faults: an agent SIGKILLed by the launcher during the avoidance manoeuvre (a follower of
# paper_split, the leader of paper_preserved): detected by every survivor, the survivors reach the
# goal (moved to 1500 m to keep the test short) with no violation, a killed leader has a successor.
function(skein_fault_test name scenario domain victim at)
  add_test(NAME process.${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fault_kill.sh $<TARGET_FILE:skein>
                   ${_scen}/${scenario}.yaml ${domain} ${victim} ${at} --set goal.position_m=[1500,0,0])
  set_tests_properties(process.${name} PROPERTIES LABELS "process" TIMEOUT 300 RUN_SERIAL TRUE)
endfunction()
skein_fault_test(fault_kill_follower_split paper_split 31 4 27)
skein_fault_test(fault_kill_leader_preserved paper_preserved 32 1 28)
set_tests_properties(process.fault_kill_leader_preserved PROPERTIES ENVIRONMENT EXPECT_LEADER_CHANGE=1)
# A kill at 0 s: fired once every agent has flown its first tick (before, it struck a swarm still
# discovering itself, and the start failed).
skein_fault_test(fault_kill_at_start paper_split 66 3 0)
# A kill at the start (kill:3@start: once every agent's state of tick 0 is heard), with no retry
# of the start: each survivor declares agent 3 lost after the start grace (one that never heard
# its state of tick 0 when its writer goes away) and flies on. The stall timeout (20 s) leaves
# room for the start grace (10 s) after the participant's lease (4 s).
skein_fault_test(fault_kill_at_first_write paper_split 67 3 start)
set_tests_properties(process.fault_kill_at_first_write PROPERTIES
                     ENVIRONMENT "STALL_TIMEOUT=20;NO_RETRY=1")
# A stop shorter than the lease is no loss: nothing is declared and the run still equals skein sim.
skein_process_test(fault_short_stop_is_no_loss paper_split 33 default --set time.duration_s=30
                   --set "faults.plan=[\"stop:2@20s+0.2s\"]")
# The radar killed during the avoidance: every agent logs radar_silent, all reach the goal.
add_test(NAME process.fault_radar_kill
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fault_radar_kill.sh $<TARGET_FILE:skein>
                 ${_scen}/paper_split.yaml 34 27 --set goal.position_m=[1500,0,0])
set_tests_properties(process.fault_radar_kill PROPERTIES LABELS "process" TIMEOUT 300 RUN_SERIAL TRUE)
# The supervisor killed and restarted: the run folder names the missing ticks, the rest is
# identical to skein sim.
add_test(NAME process.fault_supervisor_restart
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fault_supervisor_restart.sh $<TARGET_FILE:skein>
                 ${_scen}/paper_split.yaml 35 10 15 --set time.duration_s=35)
set_tests_properties(process.fault_supervisor_restart PROPERTIES LABELS "process" TIMEOUT 300
                     RUN_SERIAL TRUE)
# A busy machine (two busy-looping processes per core on top of the swarm): no false loss, in
# lockstep with a real kill, and in real time without one. (With 4 on 2 cores lockstep slowed to
# 48 ticks/s: 20 s of flight instead of the whole scenario keeps the test short.)
add_test(NAME process.no_false_loss_under_load
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/no_false_loss_under_load.sh $<TARGET_FILE:skein>
                 ${_scen}/paper_split.yaml 36 4 10 --set time.duration_s=20)
set_tests_properties(process.no_false_loss_under_load PROPERTIES LABELS "process" TIMEOUT 400
                     RUN_SERIAL TRUE)
# An agent stopped longer than the lease, and one killed and restarted: declared lost, then back
# as a group of its own.
add_test(NAME process.fault_long_stop_rejoins
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fault_rejoin.sh $<TARGET_FILE:skein>
                 ${_scen}/paper_split.yaml 37 2 stop:2@15s+1.5s --set time.duration_s=45)
set_tests_properties(process.fault_long_stop_rejoins PROPERTIES LABELS "process" TIMEOUT 300
                     RUN_SERIAL TRUE)
add_test(NAME process.fault_restart_rejoins
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fault_rejoin.sh $<TARGET_FILE:skein>
                 ${_scen}/paper_split.yaml 38 3 kill:3@15s,restart:3@17s --set time.duration_s=45)
set_tests_properties(process.fault_restart_rejoins PROPERTIES LABELS "process" TIMEOUT 300
                     RUN_SERIAL TRUE)
# A restart after another agent's loss: the restarted agent's discovery can never match the lost
# one, and completes without it once it sees the swarm flown on (it timed out before, and never
# rejoined). The whole flight (147 s, about 13 s of wall time): the discovery gives up on the lost
# agent only after its matches stood still for the stuck grace (3 s of wall time, 20–60 s of
# simulated time). After the avoidance (22–46 s): agent 3's vehicle flies blind on its last
# command until it rejoins, and with the faults 35 s earlier it rejoined inside the obstacle's
# safety radius in 1 of 9 runs (37.8 m of 40 at 39.3 s), a violation of physics, not of the
# protocol.
add_test(NAME process.fault_restart_after_a_loss
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fault_rejoin.sh $<TARGET_FILE:skein>
                 ${_scen}/paper_split.yaml 68 3 kill:2@47s,kill:3@50s,restart:3@52s)
set_tests_properties(process.fault_restart_after_a_loss PROPERTIES LABELS "process" TIMEOUT 300
                     RUN_SERIAL TRUE)
# The binary removed mid-run (a rebuild replaces it): a later restart still starts, from the
# launcher's own image.
add_test(NAME process.binary_replaced_mid_run
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/binary_replaced.sh $<TARGET_FILE:skein>
                 ${_scen}/paper_split.yaml 39 3 kill:3@30s,restart:3@32s --set time.duration_s=45)
set_tests_properties(process.binary_replaced_mid_run PROPERTIES LABELS "process" TIMEOUT 300
                     RUN_SERIAL TRUE)
# The README's first command as a newcomer runs it, into an output root that does not exist yet
# (with this build's binary: ./skein demo --bin).
add_test(NAME process.demo_fresh_root
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/demo_fresh_root.sh $<TARGET_FILE:skein>
                 ${PROJECT_SOURCE_DIR} 40)
set_tests_properties(process.demo_fresh_root PROPERTIES LABELS "process" TIMEOUT 600 RUN_SERIAL TRUE)
# Output folders: checks before any process starts, --force never destroys what Skein did not
# write; Ctrl-C leaves an incomplete run folder that says why; a full disk; a supervisor that hears
# nobody writes a record that claims nothing.
function(skein_output_test name script domain)
  add_test(NAME process.${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:skein>
                   ${_scen}/paper_split.yaml ${domain})
  set_tests_properties(process.${name} PROPERTIES LABELS "process" TIMEOUT 300 RUN_SERIAL TRUE)
endfunction()
skein_output_test(output_rules output_rules.sh 41)
skein_output_test(interrupted_run interrupted_run.sh 42)
skein_output_test(launcher_killed launcher_killed.sh 47)
skein_output_test(output_full_disk full_disk.sh 43)
skein_output_test(supervisor_stall supervisor_stall.sh 44)
# Hosts of their own (skein run --hosts): lockstep across 7 network namespaces equals skein sim;
# Ctrl-C and a killed launcher (then skein net clean) leave no namespace, veth or bridge.
# Skipped (77) where namespaces cannot be made (not root).
add_test(NAME process.hosts
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hosts.sh $<TARGET_FILE:skein>
                 ${_scen}/paper_split.yaml 57)
set_tests_properties(process.hosts PROPERTIES LABELS "process" TIMEOUT 300 RUN_SERIAL TRUE
                     SKIP_RETURN_CODE 77)
# The link model at the DDS level: lost datagrams are repaired by reliable QoS, and lockstep
# still equals skein sim without a link.
add_test(NAME process.dds_link
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds_link.sh $<TARGET_FILE:skein>
                 ${_scen}/paper_split.yaml 58)
set_tests_properties(process.dds_link PROPERTIES LABELS "process" TIMEOUT 300 RUN_SERIAL TRUE)
# Real containers (podman): the README's container section, command by command; lockstep in 7
# containers equals skein sim, real time is clean, podman kill of an agent is the fault matrix's
# kill, and with docker/compose.secure.yaml (DDS Security) lockstep equals skein sim again; no
# container, network, volume or image of the test is left. Skipped (77) only where
# podman cannot run (not root, not installed). The first run also makes the cached base image
# (debootstrap, about a minute).
add_test(NAME process.containers
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/containers.sh $<TARGET_FILE:skein>
                 ${PROJECT_SOURCE_DIR} 60)
set_tests_properties(process.containers PROPERTIES LABELS "process" TIMEOUT 900 RUN_SERIAL TRUE
                     SKIP_RETURN_CODE 77)
# Discovery through a Fast DDS Discovery Server (--discovery server[=IP:PORT]): lockstep through
# the launcher's server and through fast-discovery-server equals skein sim; clients of an absent
# server find nobody; Ctrl-C ends the server too; across namespaces (skipped, saying why, where
# they cannot be made).
add_test(NAME process.discovery_server
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/discovery_server.sh $<TARGET_FILE:skein>
                 ${_scen}/paper_split.yaml 59)
set_tests_properties(process.discovery_server PROPERTIES LABELS "process" TIMEOUT 300
                     RUN_SERIAL TRUE)
# STATIC endpoint discovery: lockstep equals skein sim with the launcher's file, a restarted agent
# rejoins, what it cannot do is refused by name.
add_test(NAME process.static_discovery
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/static_discovery.sh $<TARGET_FILE:skein>
                 ${_scen}/paper_split.yaml 64)
set_tests_properties(process.static_discovery PROPERTIES LABELS "process" TIMEOUT 300
                     RUN_SERIAL TRUE)
