// Who is alive: losses from liveliness events, told apart from a restarted agent's dead
// predecessor and from an agent that finished its run.
#include "skein/membership/peer_watch.hpp"

#include <set>

#include <gtest/gtest.h>

namespace skein::membership {
namespace {

TEST(PeerWatch, TheCurrentWritersExpiryIsALoss) {
  PeerWatch w({1, 2, 3});
  w.on_sample(2, "guid-2", 40, 1'000'000'000, false);
  w.on_sample(2, "guid-2", 41, 1'010'000'000, false);
  const std::optional<Loss> l = w.on_writer_lost(2U, "guid-2", 1'600'000'000);
  ASSERT_TRUE(l.has_value());
  EXPECT_EQ(l->id, 2U);
  EXPECT_EQ(l->last_tick, 41U);
  EXPECT_EQ(l->silence_ns, 590'000'000);
  EXPECT_TRUE(w.lost(2));
  EXPECT_EQ(w.live(), (std::set<guidance::AgentId>{1, 3}));
  // Reported twice (two readers): one loss.
  EXPECT_FALSE(w.on_writer_lost(2U, "guid-2", 1'700'000'000).has_value());
  EXPECT_EQ(w.losses().size(), 1U);
}

TEST(PeerWatch, ADeadPredecessorOrAStrangerIsNoLoss) {
  PeerWatch w({1, 2});
  w.on_sample(1, "old", 5, 100, false);
  w.on_sample(1, "new", 0, 200, false);  // restarted: a new writer GUID
  EXPECT_FALSE(w.on_writer_lost(1U, "old", 300).has_value());
  EXPECT_FALSE(w.on_writer_lost(std::nullopt, "never-seen", 300).has_value());
  EXPECT_FALSE(w.on_writer_lost(2U, "", 300).has_value());  // agent 2 never sent anything
  EXPECT_EQ(w.live().size(), 2U);
  EXPECT_TRUE(w.on_writer_lost(std::nullopt, "new", 400).has_value());  // key unknown: by GUID
}

// Overload: a peer that said it was late, or a watcher that is late itself, only suspects the
// loss; heard again within the grace it is not lost, still silent after it, it is.
TEST(PeerWatch, ALatePeersExpiryIsSuspectedThenClearedOrDeclared) {
  PeerWatch w({1, 2, 3});
  w.on_sample(2, "g2", 10, 1'000, false, /*late=*/true);
  EXPECT_FALSE(w.on_writer_lost(2U, "g2", 5'000).has_value());
  EXPECT_FALSE(w.lost(2));
  EXPECT_EQ(w.suspected(), 1U);
  EXPECT_TRUE(w.expire_suspects(5'999, 1'000).empty());
  w.on_sample(2, "g2", 11, 6'000, false, false);  // heard again in time
  EXPECT_EQ(w.cleared(), 1U);
  EXPECT_TRUE(w.expire_suspects(9'000, 1'000).empty());
  EXPECT_FALSE(w.lost(2));
  // On time, but the watcher is late: suspected; silent for the grace: lost then.
  w.on_sample(3, "g3", 10, 1'000, false, false);
  EXPECT_FALSE(w.on_writer_lost(3U, "g3", 5'000, /*self_late=*/true).has_value());
  const std::vector<Loss> l = w.expire_suspects(6'000, 1'000);
  ASSERT_EQ(l.size(), 1U);
  EXPECT_EQ(l[0].id, 3U);
  EXPECT_EQ(l[0].silence_ns, 5'000);
  EXPECT_TRUE(w.lost(3));
  // On time, watcher on time: lost at once, as before.
  w.on_sample(1, "g1", 10, 1'000, false, false);
  EXPECT_TRUE(w.on_writer_lost(1U, "g1", 5'000).has_value());
  EXPECT_EQ(w.suspected(), 2U);
}

// An expiry reported less than a lease after the peer's newest accepted sample was published is
// stale (that sample asserted its liveliness): suspected, cleared when DDS says the writer is
// alive again, declared a grace later if the peer stays silent. A lease or more after it: a loss.
TEST(PeerWatch, AnExpiryWithinALeaseOfTheNewestSampleIsStaleAndOnlySuspected) {
  constexpr std::int64_t kLease = 500'000'000;
  PeerWatch w({1, 2, 3});
  w.on_sample(2, "g2", 1, 1'000'000'000, false);
  EXPECT_FALSE(w.on_writer_lost(2U, "g2", 1'095'000'000, false, kLease).has_value())
      << "95 ms after its sample";
  EXPECT_EQ(w.suspected(), 1U);
  w.on_writer_alive(2U, "g2");
  EXPECT_EQ(w.cleared(), 1U);
  EXPECT_TRUE(w.expire_suspects(2'000'000'000, kLease).empty());
  EXPECT_FALSE(w.lost(2));
  // Stale again, and then silent for the grace: lost, its silence counted from its sample.
  w.on_sample(3, "g3", 1, 1'000'000'000, false);
  EXPECT_FALSE(w.on_writer_lost(3U, "g3", 1'400'000'000, false, kLease).has_value());
  EXPECT_TRUE(w.expire_suspects(1'899'999'999, kLease).empty());
  const std::vector<Loss> l = w.expire_suspects(1'900'000'000, kLease);
  ASSERT_EQ(l.size(), 1U);
  EXPECT_EQ(l[0].id, 3U);
  EXPECT_EQ(l[0].silence_ns, 900'000'000);
  // A lease after its sample: lost at once, as before.
  w.on_sample(1, "g1", 1, 1'000'000'000, false);
  EXPECT_TRUE(w.on_writer_lost(1U, "g1", 1'500'000'000, false, kLease).has_value());
  EXPECT_EQ(w.suspected(), 2U);
}

// A watcher that did not read its inputs for half a lease or more (SIGSTOP, or starved of CPU)
// is late itself for a lease after that gap: the expiries it sees then are its own silence.
TEST(PeerWatch, AGapInTheWatchersOwnReadsMakesItLateForALease) {
  constexpr std::int64_t kLease = 500;
  PeerWatch w({1, 2});
  EXPECT_FALSE(w.note_read(0, kLease));  // the first read: no gap to measure
  EXPECT_FALSE(w.note_read(200, kLease));
  EXPECT_FALSE(w.note_read(449, kLease));  // 249 < half a lease
  EXPECT_EQ(w.starved(), 0U);
  EXPECT_TRUE(w.note_read(2'000, kLease));  // frozen for 1.55 s
  EXPECT_EQ(w.starved(), 1U);
  EXPECT_TRUE(w.note_read(2'020, kLease));  // still within a lease of the gap
  EXPECT_TRUE(w.note_read(2'200, kLease));
  EXPECT_TRUE(w.note_read(2'400, kLease));
  EXPECT_TRUE(w.note_read(2'499, kLease));
  EXPECT_FALSE(w.note_read(2'500, kLease));  // a lease after it: on time again
  EXPECT_EQ(w.starved(), 1U);
  // Used as self_late: the expiry seen right after the gap is suspected, and the peer's queued
  // samples, read next, clear it.
  w.on_sample(2, "g2", 10, 100, false);
  EXPECT_FALSE(w.on_writer_lost(2U, "g2", 5'000, w.note_read(5'000, kLease)).has_value());
  w.on_sample(2, "g2", 11, 150, false);
  EXPECT_EQ(w.cleared(), 1U);
  EXPECT_TRUE(w.expire_suspects(9'000, kLease).empty());
  EXPECT_FALSE(w.lost(2));
}

// A resumed watcher whose peers ran on without it: it took their queued samples in the same
// read as their expiries, and everything after is ahead of it (held, never accepted). The
// reader's "alive again" (a sample after the expiry) clears the suspicion; without it the peers
// were declared lost a grace later and the watcher flew on alone.
TEST(PeerWatch, AWriterAliveAgainAfterItsExpiryClearsTheSuspicionNotALoss) {
  constexpr std::int64_t kLease = 500;
  PeerWatch w({1, 2, 3});
  w.on_sample(2, "g2", 10, 100, false);
  w.on_sample(3, "g3", 10, 100, false);
  EXPECT_FALSE(w.note_read(200, kLease));
  EXPECT_TRUE(w.note_read(2'000, kLease));  // frozen for 1.8 s
  EXPECT_FALSE(w.on_writer_lost(2U, "g2", 2'000, true).has_value());
  EXPECT_FALSE(w.on_writer_lost(3U, "g3", 2'000, true).has_value());
  EXPECT_EQ(w.suspected(), 2U);
  w.on_writer_alive(2U, "g2");
  w.on_writer_alive(std::nullopt, "g3");  // key unknown: by GUID
  EXPECT_EQ(w.cleared(), 2U);
  EXPECT_TRUE(w.expire_suspects(2'000 + kLease, kLease).empty());
  EXPECT_EQ(w.live(), (std::set<guidance::AgentId>{1, 2, 3}));
  // A stranger's or a dead predecessor's writer alive: nothing; a declared loss stays.
  w.on_writer_alive(2U, "someone-else");
  EXPECT_TRUE(w.on_writer_lost(2U, "g2", 9'000).has_value());
  w.on_writer_alive(2U, "g2");
  EXPECT_TRUE(w.lost(2));
  EXPECT_EQ(w.cleared(), 2U);
}

// The start: while a peer is still at tick 0, an expiry (its own, or that of a peer waiting for
// it at tick 1) is only suspected, for the start grace (the swarm waits at the tick-0 barrier,
// and a starting swarm starves its processes). Once every live peer has been heard past tick 0,
// a lease decides again; without a start grace nothing changes.
TEST(PeerWatch, GivenAPeerAtTick0WhenALeaseExpiresThenALossOnlyAfterTheStartGrace) {
  constexpr std::int64_t kLease = 500'000'000;
  constexpr std::int64_t kStart = 10'000'000'000;
  PeerWatch w({1, 2, 3, 4});
  for (guidance::AgentId id : {1U, 2U, 3U, 4U}) {
    w.on_sample(id, "guid-" + std::to_string(id), 0, 1'000'000'000, false);
  }
  w.on_sample(1, "guid-1", 1, 1'100'000'000, false);
  w.on_sample(4, "guid-4", 1, 1'100'000'000, false);
  EXPECT_FALSE(w.on_writer_lost(2U, "guid-2", 3'000'000'000, false, kLease, kStart).has_value());
  EXPECT_FALSE(w.on_writer_lost(3U, "guid-3", 3'000'000'000, false, kLease, kStart).has_value());
  // Agent 4 is past tick 0, but waits at tick 1 for agents 2 and 3: still the start.
  EXPECT_FALSE(w.on_writer_lost(4U, "guid-4", 3'000'000'000, false, kLease, kStart).has_value());
  EXPECT_EQ(w.suspected(), 3U);
  // A lease later all three are still only suspects. Agent 3 is heard past tick 0, agent 4
  // again (its keep-alive: a repeated tick the gate does not take): both cleared.
  EXPECT_TRUE(w.expire_suspects(3'600'000'000, kLease).empty());
  w.on_sample(3, "guid-3", 1, 3'700'000'000, false);
  w.on_writer_alive(4U, "guid-4");
  EXPECT_EQ(w.cleared(), 2U);
  EXPECT_TRUE(w.expire_suspects(12'999'000'000, kLease).empty());
  // Agent 2, silent for the whole start grace, really died at tick 0: lost.
  const std::vector<Loss> l = w.expire_suspects(13'000'000'000, kLease);
  ASSERT_EQ(l.size(), 1U);
  EXPECT_EQ(l[0].id, 2U);
  EXPECT_EQ(l[0].last_tick, 0U);
  EXPECT_EQ(l[0].silence_ns, 12'000'000'000);
  EXPECT_EQ(w.live(), (std::set<guidance::AgentId>{1, 3, 4}));
  // Every live peer is past tick 0: the start is over, and a lease decides.
  EXPECT_TRUE(w.on_writer_lost(4U, "guid-4", 14'000'000'000, false, kLease, kStart).has_value());
  // Without a start grace, an expiry at tick 0 is a loss at once.
  PeerWatch plain({1, 2});
  plain.on_sample(2, "guid-2", 0, 1'000'000'000, false);
  EXPECT_TRUE(plain.on_writer_lost(2U, "guid-2", 3'000'000'000, false, kLease).has_value());
}

// An agent killed just after its first write: a peer that never heard it gets only its writer
// going away. That is a suspicion, declared after the start grace unless the agent is heard
// (an agent that rebuilt its participant before writing); an agent already heard is judged by
// its current writer's lease alone.
TEST(PeerWatch, GivenAnAgentNeverHeardWhenItsWriterGoesAwayThenALossAfterTheStartGrace) {
  constexpr std::int64_t kLease = 500'000'000;
  constexpr std::int64_t kStart = 10'000'000'000;
  PeerWatch w({1, 2, 3, 4});
  w.on_sample(1, "guid-1", 0, 1'000'000'000, false);
  w.on_sample(2, "guid-2", 0, 1'000'000'000, false);
  w.on_unheard_writer_lost(3, 4'000'000'000, kStart);
  w.on_unheard_writer_lost(4, 4'000'000'000, kStart);
  w.on_unheard_writer_lost(2, 4'000'000'000, kStart);  // heard: not this rule's to judge
  w.on_unheard_writer_lost(9, 4'000'000'000, kStart);  // not in the scenario
  EXPECT_EQ(w.suspected(), 2U);
  w.on_unheard_writer_lost(3, 4'500'000'000, kStart);  // a second reader's report: one suspicion
  EXPECT_EQ(w.suspected(), 2U);
  EXPECT_TRUE(w.expire_suspects(13'999'000'000, kLease).empty());
  // Agent 4 rebuilt its participant: its new writer's first sample clears the suspicion.
  w.on_sample(4, "guid-4b", 0, 5'000'000'000, false);
  EXPECT_EQ(w.cleared(), 1U);
  const std::vector<Loss> l = w.expire_suspects(14'000'000'000, kLease);
  ASSERT_EQ(l.size(), 1U);
  EXPECT_EQ(l[0].id, 3U);
  EXPECT_FALSE(l[0].heard);
  EXPECT_EQ(l[0].last_tick, 0U);
  EXPECT_EQ(l[0].silence_ns, 0);
  EXPECT_EQ(describe_silence(l[0]),
            "never heard: its state writer went away before any sample of it came");
  EXPECT_EQ(w.live(), (std::set<guidance::AgentId>{1, 2, 4}));
  w.on_unheard_writer_lost(3, 15'000'000'000, kStart);  // lost already: nothing more
  EXPECT_EQ(w.losses().size(), 1U);
  // Without a start grace the suspicion still lasts a lease: never declared at once.
  PeerWatch plain({1, 2});
  plain.on_unheard_writer_lost(2, 1'000'000'000, 0);
  EXPECT_TRUE(plain.expire_suspects(1'499'000'000, kLease).empty());
  EXPECT_EQ(plain.expire_suspects(1'500'000'000, kLease).size(), 1U);
}

// A never-heard agent whose participant is rebuilt: its new state writer matching clears the
// suspicion, however long its first sample takes; the suspicion comes back when that writer too
// goes away unheard. A heard, lost or unknown agent is unaffected.
TEST(PeerWatch, GivenANeverHeardAgentWhoseNewWriterMatchesThenItIsNoLongerSuspected) {
  constexpr std::int64_t kLease = 500'000'000;
  constexpr std::int64_t kStart = 10'000'000'000;
  PeerWatch w({1, 2, 3});
  w.on_unheard_writer_lost(2, 1'000'000'000, kStart);
  w.on_unheard_writer_lost(3, 1'000'000'000, kStart);
  w.on_unheard_writer_matched(2);
  w.on_unheard_writer_matched(9);  // not in the scenario
  EXPECT_EQ(w.cleared(), 1U);
  const std::vector<Loss> l = w.expire_suspects(60'000'000'000, kLease);
  ASSERT_EQ(l.size(), 1U);
  EXPECT_EQ(l[0].id, 3U);
  EXPECT_TRUE(w.live().count(2) > 0);
  w.on_unheard_writer_matched(3);  // lost already: it stays lost
  EXPECT_TRUE(w.lost(3));
  EXPECT_EQ(w.cleared(), 1U);
  // The rebuilt writer goes away too, still unheard: suspected again, declared a start grace on.
  w.on_unheard_writer_lost(2, 61'000'000'000, kStart);
  EXPECT_TRUE(w.expire_suspects(61'000'000'000 + kStart - 1, kLease).empty());
  ASSERT_EQ(w.expire_suspects(61'000'000'000 + kStart, kLease).size(), 1U);
  EXPECT_TRUE(w.lost(2));
  // A heard agent's suspicion is a lease expiry: a match of another writer does not clear it.
  PeerWatch heard({1, 2});
  heard.on_sample(2, "g2", 3, 1'000'000'000, false, /*late=*/true);
  EXPECT_FALSE(heard.on_writer_lost(2U, "g2", 1'600'000'000).has_value());  // late: suspected
  heard.on_unheard_writer_matched(2);
  EXPECT_EQ(heard.cleared(), 0U);
}

// A process that stops waiting for an agent at its start: lost a lease later unless heard, also
// when that agent was already suspected with the (longer) start grace.
TEST(PeerWatch, GivenAnAgentGivenUpAtTheStartThenItIsLostALeaseLater) {
  constexpr std::int64_t kLease = 500'000'000;
  constexpr std::int64_t kStart = 10'000'000'000;
  PeerWatch w({1, 2, 3, 4});
  w.on_sample(4, "g4", 0, 1'000'000'000, false);
  w.on_unheard_writer_lost(3, 1'000'000'000, kStart);  // its writer went: the start grace
  w.give_up(2, 5'000'000'000);
  w.give_up(3, 5'000'000'000);
  w.give_up(4, 5'000'000'000);  // heard: not given up
  EXPECT_EQ(w.suspected(), 2U);
  EXPECT_TRUE(w.expire_suspects(5'000'000'000 + kLease - 1, kLease).empty());
  const std::vector<Loss> l = w.expire_suspects(5'000'000'000 + kLease, kLease);
  ASSERT_EQ(l.size(), 2U);
  EXPECT_EQ(l[0].id, 2U);
  EXPECT_EQ(l[1].id, 3U);
  EXPECT_FALSE(l[1].heard);
  EXPECT_FALSE(w.lost(4));
}

TEST(PeerWatch, AHeardLossDescribesItsSilence) {
  PeerWatch w({1, 2});
  w.on_sample(2, "g", 7, 1'000'000'000, false);
  const std::optional<Loss> l = w.on_writer_lost(2U, "g", 1'600'000'000);
  ASSERT_TRUE(l.has_value());
  EXPECT_TRUE(l->heard);
  EXPECT_EQ(describe_silence(*l), "silent for 600 ms since its sample of tick 7");
}

// A peer that asks to rejoin is out of the swarm: lost at once, however alive its writer is,
// and only once; not when another writer asks for it (a restarted agent's new process, a
// forger), nor for a finished or unknown agent; a rejoin brings it back.
TEST(PeerWatch, GivenAPeerAskingToRejoinThenItIsLostAtOnce) {
  PeerWatch w({1, 2, 3});
  w.on_sample(2, "g2", 0, 1'000'000'000, false);
  EXPECT_FALSE(w.on_rejoin_request(2, "other", 1'100'000'000).has_value()) << "not its writer";
  EXPECT_FALSE(w.lost(2));
  const std::optional<Loss> l = w.on_rejoin_request(2, "g2", 1'100'000'000);
  ASSERT_TRUE(l.has_value());
  EXPECT_TRUE(l->asked_to_rejoin);
  EXPECT_EQ(l->last_tick, 0U);
  EXPECT_EQ(describe_silence(*l), "it asks to rejoin: it is out of the swarm");
  EXPECT_TRUE(w.lost(2));
  EXPECT_EQ(w.live(), (std::set<guidance::AgentId>{1, 3}));
  ASSERT_EQ(w.losses().size(), 1U);
  EXPECT_TRUE(w.losses()[0].asked_to_rejoin);
  EXPECT_FALSE(w.on_rejoin_request(2, "g2", 1'200'000'000).has_value()) << "lost already";
  w.on_sample(3, "g3", 5, 1'000'000'000, /*final=*/true);
  EXPECT_FALSE(w.on_rejoin_request(3, "g3", 1'200'000'000).has_value()) << "finished";
  EXPECT_FALSE(w.on_rejoin_request(9, "g9", 1'200'000'000).has_value()) << "no such agent";
  w.revive(2);
  EXPECT_FALSE(w.lost(2));
  // Never heard, asking at once (an agent that started after the swarm flew on): lost too.
  EXPECT_TRUE(w.on_rejoin_request(1, "g1", 1'300'000'000).has_value());
  EXPECT_FALSE(w.losses().back().heard);
}

TEST(PeerWatch, AFinishedAgentIsNeverLost) {
  PeerWatch w({1, 2});
  w.on_sample(2, "g", 100, 100, true);
  EXPECT_FALSE(w.on_writer_lost(2U, "g", 900).has_value());
  EXPECT_FALSE(w.lost(2));
}

TEST(RadarWatch, AnExpiryWhileOnTimeIsDeclaredAndTheWriterBackIsLiveAgain) {
  RadarWatch r;
  r.on_lost(1'000, false);
  EXPECT_FALSE(r.live());
  r.on_lost(2'000, false);  // already silent: stays so
  EXPECT_FALSE(r.live());
  r.on_alive();
  EXPECT_TRUE(r.live());
  r.on_alive();
  EXPECT_TRUE(r.live());
  EXPECT_EQ(r.suspected(), 0U);
}

TEST(RadarWatch, AnExpiryWhileLateIsSuspectedThenClearedOrDeclaredAGraceLater) {
  const std::int64_t grace = 1'000'000'000;
  RadarWatch r;
  r.on_lost(5 * grace, true);  // this process was late: only suspected
  EXPECT_TRUE(r.live());
  EXPECT_TRUE(r.suspected_now());
  r.expire(5 * grace + grace - 1, grace);
  EXPECT_TRUE(r.live());
  r.on_alive();  // its queued samples renewed it: forgotten, nothing changed
  EXPECT_TRUE(r.live());
  EXPECT_FALSE(r.suspected_now());
  r.expire(10 * grace, grace);
  EXPECT_TRUE(r.live());
  EXPECT_EQ(r.suspected(), 1U);
  EXPECT_EQ(r.cleared(), 1U);

  r.on_lost(20 * grace, true);       // late again, and this time the radar is dead
  r.on_lost(20 * grace + 1, false);  // one suspicion at a time
  EXPECT_TRUE(r.live());
  r.expire(21 * grace, grace);
  EXPECT_FALSE(r.live());
  EXPECT_EQ(r.suspected(), 2U);
  EXPECT_EQ(r.cleared(), 1U);
}

}  // namespace
}  // namespace skein::membership
