#include "clients/mission/state_records.h"

#include <gtest/gtest.h>

namespace quadmpc::clients {
namespace {

msg::RobotState State(std::uint64_t seq) {
  msg::RobotState s;
  s.seq(seq);
  s.stamp(0.002 * seq);
  return s;
}
msg::ControllerStatus Status(std::uint64_t state_seq, double stamp, std::uint64_t solves = 0) {
  msg::ControllerStatus s;
  s.state_seq(state_seq);
  s.stamp(stamp);
  s.mpc_solves(solves);
  return s;
}
msg::FootForces Forces(std::uint64_t state_seq, double stamp) {
  msg::FootForces f;
  f.state_seq(state_seq);
  f.stamp(stamp);
  return f;
}
void Answer(StateRecords* records, std::uint64_t seq, double written, std::uint64_t solves = 0) {
  records->AddStatus(Status(seq, 0.002 * seq, solves), written);
  records->AddForces(Forces(seq, 0.002 * seq), written);
  records->AddCommand(seq, 0.002 * seq, written);
}

TEST(StateRecords, EachStateIsJoinedWithTheAnswerToItWhateverTheOrderOfArrival) {
  StateRecords records;
  // State 1 first, its answer after; state 2's answer before the state.
  records.AddState(State(1), 10.0);
  Answer(&records, 2, 10.010, 2);
  StateRecord r;
  EXPECT_FALSE(records.Next(&r)) << "state 1 has no answer yet";
  Answer(&records, 1, 10.001, 1);
  records.AddState(State(2), 10.004);
  ASSERT_TRUE(records.Next(&r));
  EXPECT_EQ(r.state.seq(), 1u);
  EXPECT_TRUE(r.complete());
  EXPECT_EQ(r.status.mpc_solves(), 1u);
  EXPECT_NEAR(r.latency_ms, 1.0, 1e-6);
  ASSERT_TRUE(records.Next(&r));
  EXPECT_EQ(r.state.seq(), 2u);
  EXPECT_EQ(r.status.mpc_solves(), 2u) << "the answer that came first is state 2's";
  EXPECT_NEAR(r.latency_ms, 6.0, 1e-6);
  EXPECT_FALSE(records.Next(&r));
  EXPECT_EQ(records.incomplete(), 0u);
  EXPECT_EQ(records.states_lost(), 0u);
}

TEST(StateRecords, AnAnswerWithAnotherStampIsNotThisStatesAnswer) {
  StateRecords records;
  records.AddStatus(Status(5, 99.0), 1.0);  // e.g. an earlier sim session's state 5
  records.AddState(State(5), 1.0);
  records.AddStatus(Status(5, 0.010 + 1.0), 1.0);  // neither
  StateRecord r;
  EXPECT_FALSE(records.Next(&r));
  ASSERT_TRUE(records.Next(&r, /*flush=*/true));
  EXPECT_FALSE(r.has_status);
  EXPECT_EQ(records.incomplete(), 1u);
}

TEST(StateRecords, ARecordGoesOutWithoutTheAnswersThatALaterStateGotInstead) {
  StateRecords records;
  records.AddState(State(1), 0.0);
  records.AddState(State(2), 0.0);
  StateRecord r;
  records.AddStatus(Status(2, 0.004), 0.0);
  records.AddForces(Forces(2, 0.004), 0.0);
  EXPECT_FALSE(records.Next(&r)) << "state 1's JointCommand may still come";
  records.AddCommand(1, 0.002, 0.0005);
  ASSERT_TRUE(records.Next(&r)) << "state 2's status and forces came: state 1's will not";
  EXPECT_EQ(r.state.seq(), 1u);
  EXPECT_TRUE(r.has_command);
  EXPECT_FALSE(r.has_status);
  EXPECT_EQ(records.incomplete(), 1u);
  EXPECT_FALSE(records.Next(&r)) << "state 2 waits for its command";
}

TEST(StateRecords, ARecordWithoutAnswerGoesOutAfterMaxWaitNewerStates) {
  StateRecords records(3);
  records.AddState(State(1), 0.0);
  StateRecord r;
  for (std::uint64_t seq = 2; seq <= 3; ++seq) {
    records.AddState(State(seq), 0.0);
    EXPECT_FALSE(records.Next(&r));
  }
  records.AddState(State(4), 0.0);
  ASSERT_TRUE(records.Next(&r));
  EXPECT_EQ(r.state.seq(), 1u);
  EXPECT_FALSE(r.complete());
  EXPECT_EQ(records.incomplete(), 1u);
}

TEST(StateRecords, MissingSeqsAreCountedAsLostAndRepeatsIgnored) {
  StateRecords records;
  records.AddState(State(1), 0.0);
  records.AddState(State(1), 0.0);  // a lock-step resend
  records.AddState(State(4), 0.0);  // 2, 3 lost
  records.AddState(State(5), 0.0);
  records.AddState(State(10), 0.0);  // 6..9 lost
  Answer(&records, 4, 1.0);
  EXPECT_EQ(records.states_added(), 4u);
  EXPECT_EQ(records.states_lost(), 6u);
  EXPECT_EQ(records.gaps(), 2u);
  EXPECT_EQ(records.longest_gap(), 4u);
  StateRecord r;
  ASSERT_TRUE(records.Next(&r, true));
  EXPECT_EQ(r.state.seq(), 1u);
  ASSERT_TRUE(records.Next(&r, true));
  EXPECT_EQ(r.state.seq(), 4u);
  EXPECT_TRUE(r.complete()) << "found behind a hole in the seqs";
}

TEST(StateRecords, ANewSessionStartsItsSeqsAgainAndKeepsTheCounters) {
  StateRecords records;
  records.AddState(State(1), 0.0);
  records.AddState(State(3), 0.0);           // 2 lost
  records.AddStatus(Status(5, 0.010), 0.0);  // an answer to a state the old session never sent
  StateRecord r;
  while (records.Next(&r, true)) {}
  records.NewSession();
  records.AddState(State(1), 1.0);  // not a repeat: the new session's first state
  EXPECT_EQ(records.states_added(), 3u);
  EXPECT_EQ(records.states_lost(), 1u) << "counted over both sessions";
  for (std::uint64_t seq = 2; seq <= 5; ++seq) records.AddState(State(seq), 1.0);
  ASSERT_TRUE(records.Next(&r, true));
  EXPECT_EQ(r.state.seq(), 1u);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(records.Next(&r, true));
  ASSERT_TRUE(records.Next(&r, true));
  EXPECT_EQ(r.state.seq(), 5u);
  EXPECT_FALSE(r.has_status) << "the old session's early answer was dropped";
}

// A service that outlived the sim sends its last answers (transient local) before our
// first state; the new sim repeats the same (seq, stamp) pairs. Those answers, written
// seconds before the first state, are history: the answers written after it are joined.
TEST(StateRecords, AnswersWrittenBeforeTheFirstStateAreHistory) {
  StateRecords records;
  for (std::uint64_t seq = 3; seq <= 4; ++seq) Answer(&records, seq, 50.0, 100 + seq);
  records.AddState(State(1), 60.0);  // the first state, 10 s later
  EXPECT_EQ(records.answers_from_before(), 6u) << "2 statuses, 2 forces, 2 commands";
  Answer(&records, 1, 60.001, 1);
  // Early for state 3, within the clock margin of the first state: an answer.
  Answer(&records, 3, 60.0 - 0.4, 3);
  records.AddState(State(2), 60.002);
  records.AddState(State(3), 60.004);
  Answer(&records, 2, 60.003, 2);
  Answer(&records, 4, 55.0, 104);  // history arriving late: dropped at once
  records.AddState(State(4), 60.006);
  Answer(&records, 4, 60.007, 4);
  StateRecord r;
  for (std::uint64_t seq = 1; seq <= 4; ++seq) {
    ASSERT_TRUE(records.Next(&r, true));
    EXPECT_EQ(r.state.seq(), seq);
    EXPECT_TRUE(r.complete()) << seq;
    EXPECT_EQ(r.status.mpc_solves(), seq) << "this session's answer, not the history's";
  }
  EXPECT_EQ(records.answers_from_before(), 9u);
}

}  // namespace
}  // namespace quadmpc::clients
