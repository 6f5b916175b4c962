#pragma once
// LocalTransport: the in-process Transport for Slate ports (port.hpp). Several Slate processes in
// one program — on one thread or each on its own — exchange messages through one LocalTransport.
// Each subscriber has its own single-producer single-consumer queue of `depth` messages; writing
// and reading are lock-free and never allocate. Rules: one publisher per topic; advertise and
// subscribe at setup, before the first message is sent on the topic (violations throw).
#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "domo/slate/port.hpp"

namespace domo::slate {

class LocalTransport final : public Transport {
 public:
  LocalTransport();
  ~LocalTransport() override;
  LocalTransport(const LocalTransport&) = delete;
  LocalTransport& operator=(const LocalTransport&) = delete;

  std::unique_ptr<PortWriterChannel> advertise(const std::string& topic, const PortType& type) override;
  std::unique_ptr<PortReaderChannel> subscribe(const std::string& topic, const PortType& type,
                                               std::size_t depth) override;

  /// Topics known to the transport (inspection).
  std::vector<std::string> topics() const;

  struct Queue;
  struct Topic;

 private:
  Topic& topicFor(const std::string& topic, const PortType& type);

  mutable std::mutex mutex_;  // guards the topic table (setup only)
  std::map<std::string, std::unique_ptr<Topic>> topics_;
};

}  // namespace domo::slate
