#pragma once
// Peer authentication in the hello: both sides prove they hold the shared key without sending it.
//
//   subscriber -> Hello{node, client_nonce, topics}
//   publisher  -> AuthChallenge{node, server_nonce, server_mac = HMAC(key, "sigtrack-server" |
//                 client_nonce | server_nonce | publisher node)}
//   subscriber -> AuthResponse{client_mac = HMAC(key, "sigtrack-client" | server_nonce |
//                 client_nonce | subscriber node)}
//   publisher  -> AuthResult{accepted, reason}
//
// Fresh nonces on both sides defeat replay; binding the node names stops one peer from claiming
// to be another (the motor node checks that its commands come from the configured attention node).

#include <string>
#include <string_view>

namespace sigtrack::transport {

inline constexpr std::size_t kNonceBytes = 32;

std::string random_nonce();  // kNonceBytes from OpenSSL's CSPRNG
std::string hmac_sha256(std::string_view key, std::string_view message);
std::string server_mac(std::string_view key, std::string_view client_nonce,
                       std::string_view server_nonce, std::string_view server_node);
std::string client_mac(std::string_view key, std::string_view server_nonce,
                       std::string_view client_nonce, std::string_view client_node);
// Constant-time comparison, so a wrong MAC leaks nothing through timing.
bool macs_equal(std::string_view a, std::string_view b);

}  // namespace sigtrack::transport
