#include "sigtrack/transport/auth.hpp"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <openssl/rand.h>

#include <stdexcept>

namespace sigtrack::transport {
namespace {

std::string framed(std::string_view tag, std::initializer_list<std::string_view> parts) {
  // Length-prefix every part so "ab"+"c" and "a"+"bc" give different MACs.
  std::string out(tag);
  for (auto p : parts) {
    const auto n = static_cast<std::uint32_t>(p.size());
    for (int shift = 24; shift >= 0; shift -= 8)
      out.push_back(static_cast<char>((n >> shift) & 0xff));
    out.append(p);
  }
  return out;
}

}  // namespace

std::string random_nonce() {
  std::string nonce(kNonceBytes, '\0');
  if (RAND_bytes(reinterpret_cast<unsigned char*>(nonce.data()), static_cast<int>(nonce.size())) !=
      1)
    throw std::runtime_error("OpenSSL RAND_bytes failed: no entropy for an authentication nonce");
  return nonce;
}

std::string hmac_sha256(std::string_view key, std::string_view message) {
  unsigned char out[EVP_MAX_MD_SIZE];
  unsigned int out_len = 0;
  if (HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()),
           reinterpret_cast<const unsigned char*>(message.data()), message.size(), out,
           &out_len) == nullptr)
    throw std::runtime_error("OpenSSL HMAC-SHA256 failed");
  return std::string(reinterpret_cast<const char*>(out), out_len);
}

std::string server_mac(std::string_view key, std::string_view client_nonce,
                       std::string_view server_nonce, std::string_view server_node) {
  return hmac_sha256(key, framed("sigtrack-server", {client_nonce, server_nonce, server_node}));
}

std::string client_mac(std::string_view key, std::string_view server_nonce,
                       std::string_view client_nonce, std::string_view client_node) {
  return hmac_sha256(key, framed("sigtrack-client", {server_nonce, client_nonce, client_node}));
}

bool macs_equal(std::string_view a, std::string_view b) {
  return a.size() == b.size() && CRYPTO_memcmp(a.data(), b.data(), a.size()) == 0;
}

}  // namespace sigtrack::transport
