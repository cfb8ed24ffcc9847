# Tests of the launcher (launch/): tests/launch/<part>/test_<topic>.cpp. The supervisor is run
# against launch_test_child (support/test_child.cpp), a stand-in node whose exits we choose.
add_executable(launch_test_child support/test_child.cpp)
sigtrack_project_target(launch_test_child)

function(sigtrack_add_launch_test name)
  sigtrack_add_test(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(${name} PRIVATE
    LAUNCH_TEST_CHILD="$<TARGET_FILE:launch_test_child>"
    LAUNCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} launch_test_child)
endfunction()

sigtrack_add_launch_test(test_launch_plan SOURCES plan/test_plan.cpp
  DEPS sigtrack::launch_plan LABELS unit TIMEOUT 60)
sigtrack_add_launch_test(test_launch_node_command SOURCES remote/test_node_command.cpp
  DEPS sigtrack::launch_remote sigtrack::launch_supervisor LABELS unit TIMEOUT 60)
sigtrack_add_launch_test(test_launch_supervisor SOURCES supervisor/test_supervisor.cpp
  DEPS sigtrack::launch_supervisor LABELS unit TIMEOUT 60)
# sig-launch as a process: Ctrl-C, exit codes, logs; needs bin/sig-launch built.
sigtrack_add_launch_test(test_launch_sig_launch SOURCES app/test_sig_launch.cpp
  DEPS Boost::boost LABELS integration TIMEOUT 90)
if(TARGET sig-launch)
  add_dependencies(test_launch_sig_launch sig-launch)
endif()
# deploy/systemd/ checked by systemd-analyze verify (skipped where it is not installed).
sigtrack_add_launch_test(test_launch_systemd_units SOURCES deploy/test_systemd_units.cpp
  DEPS sigtrack::config Boost::boost
  LABELS unit TIMEOUT 60)
# Real sshd in network namespaces (needs root and openssh-server; skipped otherwise).
sigtrack_add_launch_test(test_launch_ssh_netns SOURCES e2e/test_ssh_netns.cpp
  DEPS Boost::boost LABELS e2e TIMEOUT 120)
if(TARGET sig-launch)
  add_dependencies(test_launch_ssh_netns sig-launch)
endif()
