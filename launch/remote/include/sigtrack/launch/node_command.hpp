#pragma once
// The command line that starts one node of a launch plan.
//
// On this machine: `<bin_dir>/sig-x --deployment FILE --name NODE <args>` with
// SIGTRACK_CONFIG_DIR set when the plan names a config dir.
//
// On another host, over ssh (no tty, so the node's output stays byte-for-byte):
//
//   ssh <options> -T <dest> -- exec sh -c '<wrapper>' sigtrack-NODE [env VAR=..] PROGRAM ARGS...
//
// ssh joins the words after the destination with spaces and hands them to the remote user's
// shell, so every word is shell-quoted here. The wrapper runs the node in the background with
// stdin from /dev/null and watches its own stdin (the ssh channel): end of input — the launcher
// closed it, or ssh died, or the link is gone — sends the node SIGTERM, then SIGKILL after the
// stop timeout. The wrapper exits with the node's status, which ssh passes back, so the local
// supervisor sees a remote crash as the ssh process failing and restarts it like a local node.
// Without the wrapper, killing the local ssh would leave the remote node running.

#include <string>
#include <string_view>
#include <vector>

#include "sigtrack/launch/launch_plan.hpp"
#include "sigtrack/launch/launch_types.hpp"

namespace sigtrack::launch {

// One word for a POSIX shell: unchanged when it holds only characters no shell treats
// specially, else in single quotes (a ' inside written as '\'').
std::string shell_quote(std::string_view word);

// The node's own argv on its host (without ssh).
std::vector<std::string> node_argv(const LaunchPlan& plan, const LaunchNode& node);

// The sh script run on the remote host (see above); `stop_timeout_ms` before SIGKILL.
std::string remote_wrapper_script(std::uint32_t stop_timeout_ms);

// The words after the ssh destination: `exec sh -c <script> sigtrack-NODE [env ..] argv...`,
// each quoted for the remote shell.
std::vector<std::string> remote_command_words(
    const std::vector<std::string>& argv,
    const std::vector<std::pair<std::string, std::string>>& env, const std::string& node_name,
    std::uint32_t stop_timeout_ms);

// What the supervisor runs for `node`: the node itself, or the ssh client.
ProcessSpec node_process(const LaunchPlan& plan, const LaunchNode& node);

// "sound  sig-sound  local  127.0.0.1:7101  /path/bin/sig-sound --deployment ..." lines.
std::string describe_plan(const LaunchPlan& plan, const std::vector<const LaunchNode*>& nodes);

}  // namespace sigtrack::launch
