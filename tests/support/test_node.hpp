#pragma once
// A node runtime for a test that plays a node of a deployment (publishes its events, subscribes
// as it would) against the real executables over loopback. Header-only; a test using it links
// sigtrack::node and sigtrack::config.
//
//   auto sound = sigtrack::testing::test_node("sound", deployment_file);
//   sound->publisher();  // listen before the node under test connects
//   sound->start();

#include <filesystem>
#include <memory>
#include <string>

#include "sigtrack/config/deployment.hpp"
#include "sigtrack/node/node_main.hpp"
#include "sigtrack/node/node_runtime.hpp"

namespace sigtrack::testing {

inline std::unique_ptr<node::NodeRuntime> test_node(const std::string& name,
                                                    const std::filesystem::path& deployment) {
  node::RuntimeSettings rs;
  rs.node_name = name;
  rs.deployment = config::load_deployment_file(deployment);
  rs.key = config::load_shared_key(rs.deployment.auth);
  rs.logger = node::make_node_logger(name, "warn");
  return std::make_unique<node::NodeRuntime>(std::move(rs));
}

}  // namespace sigtrack::testing
