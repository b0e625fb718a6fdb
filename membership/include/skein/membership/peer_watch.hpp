// Who of the swarm is still alive, as one process sees it (no DDS here: the app feeds it the
// validated samples with their writer GUIDs and the readers' liveliness events).
//
// An agent is lost when the liveliness of its current writer expires (MANUAL_BY_TOPIC: every
// sample asserts it, and a waiting agent asserts it explicitly, so only a dead, frozen or cut-off
// agent goes silent for a whole lease; DESIGN.md §4). Its current writer is the one whose samples
// were accepted last: a restarted agent has a new writer GUID, so the expiry of its dead
// predecessor's lease — which Fast DDS may report after the new one started — is not a loss.
// An agent that ended its run normally (its final sample) is finished, never lost.
//
// Overload (real time): a process that cannot keep up says so in its samples (its steps' lateness,
// AgentState.deadline_missed). When the lease of a peer expires while that peer's last sample said
// it was late, or while this process is late itself, the loss is only suspected: it is declared a
// grace later if the peer is still silent, and forgotten if it is heard meanwhile. A starved peer
// is then not taken for a dead one; a dead or frozen one that was on time is lost at its lease.
// The same holds in both modes after this process itself did not run for half a lease (frozen by
// SIGSTOP, or starved): its own silence is not taken for everyone else's (note_read).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "skein/guidance/types.hpp"

namespace skein::membership {

struct Loss {
  guidance::AgentId id = guidance::kNoAgent;
  std::uint64_t last_tick = 0;       // tick of its last sample received
  std::int64_t last_publish_ns = 0;  // when that sample was published (CLOCK_REALTIME)
  std::int64_t silence_ns = 0;       // from that publish to the detection
  // False: no sample of it was ever accepted here (PeerWatch::on_unheard_writer_lost); the
  // publish time and silence above are then 0.
  bool heard = true;
  // It asked to rejoin (PeerWatch::on_rejoin_request): declared for what it said, not a silence.
  bool asked_to_rejoin = false;
};

// How the loss came about, for a log line: "silent for 4063 ms since its sample of tick 0", or
// for an agent never heard "never heard: its state writer went away before any sample of it
// came", or "it asks to rejoin: it is out of the swarm".
std::string describe_silence(const Loss& l);

class PeerWatch {
 public:
  explicit PeerWatch(const std::vector<guidance::AgentId>& ids);

  // An accepted sample of agent id from writer guid; late: it says its step was late.
  void on_sample(guidance::AgentId id, const std::string& guid, std::uint64_t tick,
                 std::int64_t publish_ns, bool final, bool late = false);
  // The readers reported that writer guid (of key, when known) lost its liveliness at now_ns.
  // Returns the loss when it was the current writer of a live, unfinished agent, unless the
  // peer's last sample said it was late or self_late (this process is late): then it is suspected.
  // It is suspected too when that agent's newest accepted sample was published less than lease_ns
  // before now_ns (0: no such check): every sample asserts the writer's liveliness, so that
  // expiry was decided before the sample came and is stale. Seen on a machine starved by 50
  // processes: "agent 5 lost at tick 1: silent for 95 ms since its sample of tick 1 (lease
  // 500 ms)". A writer that really died expires again a lease after its last sample, and a
  // suspect still silent a grace later is declared (expire_suspects).
  // The start: with start_grace_ns > 0, an expiry while the swarm is at its start (until every
  // live peer has been heard past tick 0: the peer itself, or one it waits for at tick 1) is
  // suspected too, and declared only start_grace_ns later if the peer is still silent. Tick
  // 0 is a barrier in both time modes, so nobody has moved while a peer is there, and a swarm
  // still discovering itself starves its processes: with 48 agents on 2 cores every start
  // declared hundreds of such losses, of peers that were keeping themselves alive at tick 0 or
  // waiting at tick 1 for those (silent 0.5–3.6 s as their readers saw it, against a 0.5 s
  // lease).
  std::optional<Loss> on_writer_lost(std::optional<std::uint32_t> key, const std::string& guid,
                                     std::int64_t now_ns, bool self_late = false,
                                     std::int64_t lease_ns = 0, std::int64_t start_grace_ns = 0);
  // The readers reported that a state writer of agent id's own participant (the port plan's id,
  // or its authenticated identity: ReceiveGate::agent_of) lost its liveliness or went away
  // (unmatched: its participant's lease expired, or it left) while no sample of id was ever
  // accepted here. That writer is no current writer, so on_writer_lost ignores it, yet it is the
  // agent's only one: an agent SIGKILLed just after its first write reached some peers only,
  // and the others, never hearing it, waited at tick 0 for it until the stall timeout (4 of 5
  // such runs by hand, 2026-12-25), and the swarm with them. The loss is suspected and declared
  // start_grace_ns later (a lease, at least) if the agent is still not heard, as a peer at the
  // start is: an agent that rebuilds its participant before its first write (StuckDiscovery)
  // leaves such an unmatched writer behind too, and its new one's first sample clears the
  // suspicion. No effect once a sample of id was accepted, or when it is lost or finished.
  void on_unheard_writer_lost(guidance::AgentId id, std::int64_t now_ns,
                              std::int64_t start_grace_ns);
  // A state writer of agent id's own participant matched while id was never heard: the agent is
  // there again, so a suspicion of on_unheard_writer_lost is cleared. That is a rebuilt
  // participant, whose first sample may still be many seconds away: when a peer died during
  // everyone's discovery, every agent rebuilt, and the radar declared all five lost at the start
  // grace (their first writers had gone away, their new ones had not written yet) and left.
  // A declared loss stays; an agent heard, lost or finished is unaffected.
  void on_unheard_writer_matched(guidance::AgentId id);
  // This process stops waiting for agent id at its start (app::Inbox::give_up_on: the swarm
  // flew on without it, or its participant is gone): suspected now and declared a lease later
  // unless heard. A never-heard suspicion already running, with its start grace, restarts as
  // this one, so that the loss comes when the process said it would. No effect once a sample of
  // id was accepted, or when it is lost or finished.
  void give_up(guidance::AgentId id, std::int64_t now_ns);
  // Agent id asks to rejoin (a sample of it from writer guid says so, AgentState.rejoin_request):
  // it is out of the swarm, whatever its writer's lease says, since it keeps asserting that
  // lease while it waits for the answer. Declared lost now (asked_to_rejoin) when live and
  // unfinished, and only when guid is its current writer, or it was never heard: another
  // writer's request (a restarted agent's, whose dead predecessor is still lost by its lease as
  // before; a forger's) declares nothing. Only a swarm that stopped waiting for it makes it ask
  // (agent::RejoinTracker), so an agent that still counts it live is held at the tick its loss
  // would come at anyway; without this, such an agent waited for it until the stall timeout.
  // Seen: two agents that both rejoined at once after their start (a peer died during their
  // discovery); the first one back waited for the second, which was still asking.
  std::optional<Loss> on_rejoin_request(guidance::AgentId id, const std::string& guid,
                                        std::int64_t now_ns);
  // The readers reported writer guid (of key, when known) alive again after a loss: a sample of
  // it came after its lease expired. A suspicion of the agent it writes for is then cleared: the
  // peer was heard again, even when that sample itself is not one the gate accepts now (a frozen
  // agent's peers ran ahead: their samples are held as ahead) or was taken before the expiry was
  // read (CI, 2026-12-24: a resumed agent took its peers' queued samples and their expiries in
  // one pump, suspected them after the samples, heard nothing it could accept for a lease, and
  // flew on alone). A declared loss stays. Also called for each sample of that writer that the
  // gate does not take now (app::Inbox::pump): Fast DDS does not always report the writer alive.
  void on_writer_alive(std::optional<std::uint32_t> key, const std::string& guid);
  // This process reads its inputs at now_ns (each pump). True from a gap of half a lease or more
  // since its previous read (it was frozen, or starved of CPU) until a lease after it: a lease
  // that expires then may have expired only in this process's view, with the peer's samples
  // still queued behind its own absence, so the expiry is suspected, not declared.
  bool note_read(std::int64_t now_ns, std::int64_t lease_ns);
  std::uint64_t starved() const { return starved_; }  // such gaps so far
  // The suspects still silent grace_ns after their lease expired (a suspect of the start: its
  // start grace, if longer): declared lost now.
  std::vector<Loss> expire_suspects(std::int64_t now_ns, std::int64_t grace_ns);
  // How many lease expiries were suspected instead of declared, and how many of those were
  // heard again in time (false losses avoided).
  std::uint64_t suspected() const { return suspected_; }
  // Whether agent id is suspected now (not declared yet).
  bool is_suspected(guidance::AgentId id) const {
    const auto it = peers_.find(id);
    return it != peers_.end() && it->second.suspect_ns.has_value();
  }
  std::uint64_t cleared() const { return cleared_; }

  // A lost agent that rejoined: live again, and lost again when its writer's lease next expires.
  void revive(guidance::AgentId id);

  // Agents not lost (finished ones included: the barrier still needs their samples up to their
  // final one, after which the run ends anyway).
  const std::set<guidance::AgentId>& live() const { return live_; }
  bool lost(guidance::AgentId id) const { return lost_.count(id) > 0; }
  const std::vector<Loss>& losses() const { return losses_; }

 private:
  struct Peer {
    std::string guid;
    std::uint64_t last_tick = 0;
    std::int64_t last_publish_ns = 0;
    bool final = false;
    bool late = false;                       // its last sample said its step was late
    std::optional<std::int64_t> suspect_ns;  // its lease expired then; not declared yet
    std::int64_t start_grace_ns = 0;         // of that suspicion, when it came at the start
  };
  Loss declare(guidance::AgentId id, Peer& p, std::int64_t now_ns);
  // The peer whose current writer guid is (of key, when known); end(): none.
  std::map<guidance::AgentId, Peer>::iterator current_writer(std::optional<std::uint32_t> key,
                                                             const std::string& guid);
  // Every live peer has been heard past tick 0 (once true, for good): the start is over.
  bool started();
  bool started_ = false;
  std::map<guidance::AgentId, Peer> peers_;
  std::set<guidance::AgentId> live_;
  std::set<guidance::AgentId> lost_;
  std::vector<Loss> losses_;
  std::uint64_t suspected_ = 0;
  std::uint64_t cleared_ = 0;
  std::optional<std::int64_t> last_read_ns_;
  std::int64_t starved_until_ns_ = 0;
  std::uint64_t starved_ = 0;
};

// The radar's liveliness as one process sees it, under PeerWatch's overload rule: when the
// radar's lease expires while this process is late (it did not read its inputs for half a lease,
// or its own step was late), the silence is only suspected. It is forgotten when the radar's
// writer is alive again (its queued samples, read after this process's own absence, renew its
// liveliness), and declared a grace later otherwise. A silent radar makes a lockstep agent stop
// waiting for tracks, so a false one would take it off skein sim's path.
class RadarWatch {
 public:
  // The radar's writer lost its liveliness at now_ns (self_late: this process is late).
  void on_lost(std::int64_t now_ns, bool self_late);
  // Its writer is alive again.
  void on_alive();
  // A suspicion still standing grace_ns after it was raised: declared now.
  void expire(std::int64_t now_ns, std::int64_t grace_ns);
  bool live() const { return live_; }
  bool suspected_now() const { return suspect_ns_.has_value(); }
  std::uint64_t suspected() const { return suspected_; }  // expiries suspected, not declared
  std::uint64_t cleared() const { return cleared_; }      // of those, alive again in time

 private:
  bool live_ = true;
  std::optional<std::int64_t> suspect_ns_;
  std::uint64_t suspected_ = 0;
  std::uint64_t cleared_ = 0;
};

}  // namespace skein::membership
