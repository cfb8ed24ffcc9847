# Brokerless pub/sub on Boost.Asio TCP with HMAC-SHA256 authentication.
sigtrack_add_area(transport
  SOURCES auth.cpp executor.cpp publisher.cpp subscriber.cpp
  DEPS sigtrack::wire sigtrack::clock Boost::boost spdlog::spdlog Threads::Threads
  PRIVATE_DEPS OpenSSL::Crypto)
target_include_directories(sigtrack_transport PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
