// merge-studio-sumo-worker: one SUMO simulation (libsumo) in its own process, driven by
// merge::sumo::World over the socket on fd 3 (merge/sumo/protocol.hpp). SUMO's own output goes to
// stdout/stderr, which the parent sends to a log file. Ends on Close, or when the parent is gone.
#include <unistd.h>

#include <cstdio>
#include <exception>
#include <string>

#include "merge/sumo/protocol.hpp"
#include "sumo_session.hpp"

namespace {

using namespace merge::sumo;
using protocol::Type;

constexpr int kChannelFd = 3;

/// Answers one request; false for Close.
bool serve(worker::SumoSession& session, const protocol::Frame& f) {
  protocol::Snapshot s;
  switch (f.type) {
    case Type::kStart: s = session.start(protocol::decode_start(f.payload)); break;
    case Type::kAdvance: s = session.advance(protocol::decode_steps(f.payload)); break;
    case Type::kInsert: s = session.insert(protocol::decode_insert(f.payload)); break;
    case Type::kStep: s = session.step(protocol::decode_step(f.payload)); break;
    case Type::kClose: return false;
    default:
      throw protocol::ProtocolError("unexpected message type " +
                                    std::to_string(static_cast<int>(f.type)));
  }
  protocol::write_frame(kChannelFd, Type::kSnapshot, protocol::encode(s));
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1) {
    std::fprintf(stderr,
                 "%s: the SUMO worker of merge-studio; it is started by merge-studio, with its\n"
                 "requests on file descriptor 3, and takes no arguments\n", argv[0]);
    return 2;
  }
  if (!protocol::write_frame(kChannelFd, Type::kHello, protocol::encode_hello())) {
    std::fprintf(stderr, "merge-studio-sumo-worker: no channel on fd 3\n");
    return 2;
  }
  worker::SumoSession session;
  for (;;) {
    protocol::Frame f;
    try {
      if (protocol::read_frame(kChannelFd, -1, f) != protocol::ReadStatus::kOk) return 0;
    } catch (const protocol::ProtocolError& e) {  // the stream cannot be trusted any more
      std::fprintf(stderr, "merge-studio-sumo-worker: %s\n", e.what());
      return 3;
    }
    try {
      if (!serve(session, f)) return 0;
    } catch (const std::exception& e) {
      if (!protocol::write_frame(kChannelFd, Type::kError, protocol::encode_text(e.what()))) return 0;
    }
  }
}
