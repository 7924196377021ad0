// The worker protocol: every message survives encoding, a damaged one is refused.
#include <gtest/gtest.h>

#include <sys/socket.h>
#include <unistd.h>

#include "merge/sumo/protocol.hpp"

using namespace merge::sumo::protocol;

TEST(Protocol, MessagesRoundTrip) {
  InsertRequest in{{"flow0.3"}, {{"v1", "listed", {"merge0", "main_out"}, 1, 50.25, 22.2, 22.2, 4.5, false}}};
  const InsertRequest out = decode_insert(encode(in));
  ASSERT_EQ(out.add.size(), 1u);
  EXPECT_EQ(out.remove, in.remove);
  EXPECT_EQ(out.add[0].edges, in.add[0].edges);
  EXPECT_EQ(out.add[0].pos_m, 50.25);
  EXPECT_EQ(out.add[0].length_m, 4.5);
  StepRequest s;
  s.ego_id = "ego";
  s.set_speed = true;
  s.speed_mps = 0.1 + 0.2;  // not representable exactly in decimal: raw doubles keep every bit
  s.change_lane = 1;
  s.yield_id = "flow1.7";
  s.yield_max_decel_mps2 = 2;
  const StepRequest t = decode_step(encode(s));
  EXPECT_EQ(t.speed_mps, s.speed_mps);
  EXPECT_EQ(t.change_lane, 1);
  EXPECT_EQ(t.yield_id, "flow1.7");
  Snapshot snap{12.3, {{"ego", "ramp0", 0, 1.5, 2.5, -0.5, 5}}, {{"ego", "v1", "collision", "merge0_1", 7.5}}};
  const Snapshot u = decode_snapshot(encode(snap));
  ASSERT_EQ(u.vehicles.size(), 1u);
  EXPECT_EQ(u.vehicles[0].accel_mps2, -0.5);
  ASSERT_EQ(u.collisions.size(), 1u);
  EXPECT_EQ(u.collisions[0].lane_id, "merge0_1");
  EXPECT_EQ(decode_start(encode(StartRequest{{"--seed", "3"}})).sumo_args[1], "3");
  EXPECT_EQ(decode_version_of_hello(encode_hello()), kVersion);
}

TEST(Protocol, DamagedMessagesAreRefused) {
  std::string p = encode(Snapshot{1.0, {{"a", "b", 0, 1, 2, 3, 4}}, {}});
  EXPECT_THROW(decode_snapshot(p.substr(0, p.size() - 3)), ProtocolError);
  EXPECT_THROW(decode_snapshot(p + "x"), ProtocolError);
  EXPECT_THROW(decode_version_of_hello(encode_text("hello")), ProtocolError);
  std::string huge_count = encode_steps(0);
  EXPECT_THROW(decode_start(std::string("\xff\xff\xff\x7f", 4)), ProtocolError);
}

TEST(Protocol, FramesOverASocketWithDeadlines) {
  int sv[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_STREAM, 0, sv), 0);
  ASSERT_TRUE(write_frame(sv[0], Type::kStep, "payload"));
  Frame f;
  ASSERT_EQ(read_frame(sv[1], 1000, f), ReadStatus::kOk);
  EXPECT_EQ(f.type, Type::kStep);
  EXPECT_EQ(f.payload, "payload");
  EXPECT_EQ(read_frame(sv[1], 50, f), ReadStatus::kTimeout);
  // Half a frame, then silence: still a timeout, not a hang.
  const std::uint32_t n = 100;
  ASSERT_EQ(send(sv[0], &n, sizeof n, 0), static_cast<ssize_t>(sizeof n));
  EXPECT_EQ(read_frame(sv[1], 50, f), ReadStatus::kTimeout);
  close(sv[0]);
  EXPECT_EQ(read_frame(sv[1], 1000, f), ReadStatus::kClosed);
  EXPECT_FALSE(write_frame(sv[1], Type::kStep, "x"));  // the peer is gone: false, no SIGPIPE
  close(sv[1]);
}
