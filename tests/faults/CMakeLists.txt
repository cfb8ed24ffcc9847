# Faults of the distributed system (issue 11, "Distributed and faults"): real sig-* processes,
# attacked, killed, partitioned or slowed down. tests/faults/<area>/test_<topic>.cpp.
function(sigtrack_add_fault_test name)
  cmake_parse_arguments(F "" "" "NEEDS" ${ARGN})
  sigtrack_add_test(${name} ${F_UNPARSED_ARGUMENTS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support
                                             ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${name} PRIVATE SIGTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  foreach(t ${F_NEEDS})
    if(TARGET ${t})
      add_dependencies(${name} ${t})
    endif()
  endforeach()
endfunction()

# An unauthenticated client (raw TCP, the common wire format) cannot move the body.
sigtrack_add_fault_test(test_faults_unauthenticated_motor SOURCES motor/test_unauthenticated_motor.cpp
  DEPS sigtrack::node sigtrack::config Boost::boost LABELS integration TIMEOUT 120
  NEEDS sig-motor)

# Kill -9 of the face node under sig-launch: restarted, rejoins, snapshots never stop. Label long:
# ~25 s of scene in real time.
sigtrack_add_fault_test(test_faults_kill_face SOURCES launch/test_kill_face.cpp
  DEPS sigtrack::node sigtrack::config Boost::boost LABELS e2e long TIMEOUT 180
  NEEDS sig-launch sig-association sig-attention sig-motor sig-sound sig-face)

# The delay relay (a transparent TCP proxy with delay and jitter: this kernel has no netem).
add_executable(faults_delay_relay relay/delay_relay.cpp)
sigtrack_project_target(faults_delay_relay)
target_link_libraries(faults_delay_relay PRIVATE Boost::boost CLI11::CLI11 Threads::Threads)

# The paper's three hosts in network namespaces (root and iproute2; skipped otherwise).
sigtrack_add_fault_test(test_faults_partition SOURCES netns/test_partition.cpp
  DEPS sigtrack::node sigtrack::config Boost::boost LABELS e2e long TIMEOUT 180
  NEEDS sig-association sig-attention sig-motor sig-sound sig-face sig-stereo)
# Delay, jitter and 1 % loss between the three hosts: two runs of the paper-2 scene (baseline,
# faulty), ~80 s.
sigtrack_add_fault_test(test_faults_delay_loss SOURCES netns/test_delay_loss.cpp
  DEPS sigtrack::node sigtrack::config sigtrack::eventlog Boost::boost OpenSSL::Crypto
  LABELS e2e long TIMEOUT 300
  NEEDS faults_delay_relay sig-association sig-attention sig-motor sig-sound sig-face sig-stereo
        sig-score sig-scene)
target_compile_definitions(test_faults_delay_loss PRIVATE
  FAULTS_DELAY_RELAY="$<TARGET_FILE:faults_delay_relay>")
