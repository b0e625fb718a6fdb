#include "skein/supervisor/supervisor_app.hpp"

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <variant>
#include <vector>

#include "skein/app/exit_codes.hpp"
#include "skein/app/role.hpp"
#include "skein/membership/decision_check.hpp"
#include "skein/sim/output_paths.hpp"
#include "skein/sim/plots.hpp"
#include "skein/sim/run_folder.hpp"
#include "skein/sim/summary.hpp"
#include "skein/supervisor/record_assembler.hpp"
#include "skein/supervisor/resume.hpp"
#include "skein/supervisor/timing_report.hpp"
#include "skein/transport/journal.hpp"

namespace skein::supervisor {

std::string journal_path(const std::string& out) {
  std::string p = out;
  while (p.size() > 1 && p.back() == '/') {
    p.pop_back();
  }
  return p + ".journal";
}

void prepare_output(const std::string& out, bool force, bool resume,
                    const std::string& scenario_path) {
  const std::string journal_file = journal_path(out);
  const bool journal_exists = std::filesystem::exists(journal_file);
  if (resume && !journal_exists) {
    throw sim::OutputError("--resume: no journal " + journal_file + " to carry on from");
  }
  if (!resume && journal_exists && !force) {
    throw sim::OutputError(journal_file +
                           " exists: the journal of an interrupted run (pass --resume to carry "
                           "on from it, or --force to start afresh)");
  }
  sim::Companion journal{journal_file,
                         [](const std::string& p) {
                           try {
                             (void)transport::read_journal(p);
                             return true;
                           } catch (const std::exception&) {
                             return false;
                           }
                         },
                         "journal"};
  sim::prepare_output_folder(out, force, {scenario_path}, {journal});
}

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

// The first signal counts (Ctrl-C, then the launcher's SIGTERM, is still an interrupt).
extern "C" void on_stop_signal(int sig) {
  if (g_stop_signal == 0) {
    g_stop_signal = sig;
  }
}

// SIGINT (Ctrl-C) and SIGTERM (the launcher stopping the run) end the loop: the run folder is
// written with what was logged, marked incomplete.
void catch_stop_signals() {
  g_stop_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// The journal of what was logged, which never fails silently: its first failure (a full disk)
// is kept, and ends the run.
class SafeJournal {
 public:
  SafeJournal(std::string path, bool append)
      : path_(std::move(path)), w_(std::in_place, path_, append) {}
  template <class Record>
  void add(const Record& r) {
    guard([&] { w_->add(r); });
  }
  void flush() {
    guard([&] { w_->flush(); });
  }
  const std::string& error() const { return error_; }
  // Closes the journal and removes its file (the run folder has everything, or nothing can be
  // kept safe any more).
  void remove() {
    w_.reset();
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }

 private:
  template <class F>
  void guard(F f) {
    if (error_.empty() && w_) {
      try {
        f();
      } catch (const transport::JournalError& e) {
        error_ = e.what();
      }
    }
  }
  std::string path_;
  std::optional<transport::JournalWriter> w_;
  std::string error_;
};

const std::string kGapWhy = "the supervisor was down";

// The receive gates' rejections per process (summary.json "rejects"): every sample carries its
// writer's counts so far, so the newest ones of each process are its totals.
class RejectReport {
 public:
  void note(const std::string& process, const std::vector<std::uint64_t>& counts) {
    std::vector<std::uint64_t>& c = counts_[process];
    c.resize(std::max(c.size(), counts.size()));
    for (std::size_t i = 0; i < counts.size(); ++i) {
      c[i] = std::max(c[i], counts[i]);
    }
  }
  // {"total": n, "by_process": {"agent 1": {"scenario_hash": 3}, ...}}: non-zero counts only.
  nlohmann::json report() const {
    nlohmann::json by = nlohmann::json::object();
    std::uint64_t total = 0;
    for (const auto& [process, c] : counts_) {
      nlohmann::json reasons = nlohmann::json::object();
      for (std::size_t i = 0; i < c.size() && i < transport::kRejectReasonCount; ++i) {
        if (c[i] > 0) {
          reasons[transport::to_string(static_cast<transport::RejectReason>(i))] = c[i];
          total += c[i];
        }
      }
      by[process] = std::move(reasons);
    }
    return {{"total", total}, {"by_process", std::move(by)}};
  }

 private:
  std::map<std::string, std::vector<std::uint64_t>> counts_;
};

class SupervisorProcess {
 public:
  explicit SupervisorProcess(const SupervisorOptions& o)
      : o_(o),
        ls_(app::load(o.common)),
        journal_file_(journal_path(o.out)),
        as_(ls_.s),
        timing_(TimingSetup{app::to_string(o.common.mode), ls_.s.dt, o.common.speedup,
                            o.launched_at_ns}),
        resume_(o.resume) {
    if (o.common.mode == app::TimeMode::kRealtime) {
      as_.allow_holes();
    }
  }

  int run() {
    if (o_.plots && !sim::gnuplot_available()) {
      std::fprintf(stderr,
                   "supervisor: gnuplot not found: install gnuplot-nox or pass --no-plots\n");
      return app::kExitBadInput;
    }
    prepare_output(o_.out, o_.force, o_.resume, o_.common.scenario_path);
    catch_stop_signals();
    transport::JournalContents replay;
    if (o_.resume) {
      replay = transport::read_journal(journal_file_);  // throws naming the file and offset
    }
    journal_.emplace(journal_file_, o_.resume);
    connect();
    if (o_.resume) {
      replay_journal(replay);
    } else {
      await_writers();
    }
    const app::Clock::time_point t_start = app::Clock::now();
    last_status_ = t_start;
    last_sample_ = t_start;
    while (!as_.finished() && listen()) {
    }
    return finish();
  }

 private:
  void connect() {
    inbox_.reset();
    part_.reset();
    part_.emplace(app::make_participant(o_.common, ls_, "supervisor", 0));
    inbox_.emplace(*part_, ls_, "supervisor",
                   app::Inbox::Topics{.tracks = true, .decisions = true, .events = true});
    inbox_->set_start_grace(app::start_grace_s(o_.common));
  }

  // A start that may rebuild (app::StuckDiscovery): until the agent_state reader has matched
  // every agent's writer, no agent is past tick 0 (each waits for this reader to acknowledge its
  // tick 0), and nothing has been taken from the readers yet. If the matches stop moving, the
  // participant is rebuilt; its new readers get tick 0 again from the writers' histories
  // (transient local). Where no rebuild can happen (discovery by unicast without security, or
  // through a server), or once every writer matched, this returns at once.
  void await_writers() {
    const app::StuckDiscovery::Setup setup =
        app::StuckDiscovery::setup_of(o_.common, ls_.s, part_->secure());
    if (!app::StuckDiscovery::may_rebuild(setup)) {
      return;
    }
    const int n = static_cast<int>(ls_.s.agents.size());
    const app::Clock::time_point start = app::Clock::now();
    int rebuilds = 0;
    app::StuckDiscovery stuck(setup, "supervisor", rebuilds);
    app::GoneLook gone_look(setup);
    while (g_stop_signal == 0 && app::seconds_since(start) < o_.common.startup_timeout_s) {
      const std::uint64_t gen = inbox_->generation();
      const bool complete = inbox_->states_matched() >= n;
      const bool rebuild = stuck.stuck(std::to_string(inbox_->states_matched()) + " of " +
                                           std::to_string(n) + " agent-state writers matched",
                                       complete);
      // The agents whose writers are missing are all gone (app::all_gone), as the agents' and
      // the radar's discoveries give up on them (app::GoneLook says when to look: without
      // --secure ahead of a rebuild, which cannot bring them back).
      if (!complete && app::may_give_up_at_start(o_.common, ls_.s, /*restarted=*/false) &&
          gone_look.due(rebuild, /*settled=*/stuck.unchanged_s() > stuck.stuck_s())) {
        const std::set<guidance::AgentId> missing = inbox_->agents_unmatched();
        const std::vector<guidance::AgentId> ids(missing.begin(), missing.end());
        if (app::all_gone(*part_, *inbox_, ids, app::gone_s(setup))) {
          std::fprintf(stderr,
                       "supervisor: discovery complete without agents %s: %s and their "
                       "agent_state writers did not match: each is lost a lease from now unless "
                       "heard\n",
                       app::id_list(ids).c_str(), app::gone_reason(app::gone_s(setup)).c_str());
          inbox_->give_up_on(ids);
          return;
        }
      }
      if (rebuild) {
        std::fprintf(stderr, "supervisor: %s\n", stuck.why().c_str());
        connect();
        stuck = app::StuckDiscovery(setup, "supervisor", ++rebuilds);
        gone_look = app::GoneLook(setup);
        continue;
      }
      if (complete) {
        return;
      }
      inbox_->wait(gen, std::chrono::milliseconds(20));
    }
  }

  void log_state(const msg::AgentState& m) {
    const membership::PeerState p = transport::from_msg(m);
    if (p.rejoin_agent != guidance::kNoAgent) {  // a lost agent is back from that tick on
      as_.rejoin(p.rejoin_agent, p.rejoin_tick);
    }
    as_.add_state(p);
    timing_.add(p);
    rejects_.note("agent " + std::to_string(p.id), p.gate_rejects);
  }
  void log_event(const msg::Event& m) {
    std::uint32_t index = 0;
    const sim::EventRecord e = transport::from_msg(m, &index);
    as_.add_event(e.tick, index, e, index >= membership::kFaultEventIndexBase);
  }

  // The journal was validated when it was written: straight to the record, in its order.
  void replay_journal(const transport::JournalContents& replay) {
    std::size_t n_states = 0;
    for (const transport::JournalRecord& r : replay.records) {
      if (const auto* m = std::get_if<msg::AgentState>(&r)) {
        log_state(*m);
        ++n_states;
      } else if (const auto* e = std::get_if<msg::Event>(&r)) {
        log_event(*e);
      } else {
        const auto& g = std::get<transport::JournalGap>(r);
        as_.flush();
        as_.skip_to(g.last_tick + 1, kGapWhy);
      }
    }
    as_.flush();
    std::printf(
        "supervisor: resumed from %s: %zu records (%zu states), record complete up to tick "
        "%llu%s\n",
        journal_file_.c_str(), replay.records.size(), n_states,
        static_cast<unsigned long long>(as_.next_tick()),
        replay.truncated_bytes > 0 ? "; a last record cut short was dropped" : "");
    std::fflush(stdout);
  }

  // Once the resumed supervisor heard every agent (or stopped waiting): where the record goes on.
  void resume_if_ready() {
    const std::optional<ResumePlan::Decision> d =
        resume_.decide(as_, app::agent_ids(ls_.s), app::seconds_since(t0_));
    if (!d) {
      return;
    }
    for (guidance::AgentId id : d->unheard) {
      std::printf("supervisor: agent %u not heard since the restart: its rows end at tick %llu\n",
                  id, static_cast<unsigned long long>(d->from));
      as_.mark_lost(id, d->from);
    }
    if (d->from > as_.next_tick()) {
      journal_->add(transport::JournalGap{as_.next_tick(), d->from - 1});
      std::printf(
          "supervisor: ticks %llu..%llu were flown while no supervisor ran: named missing in the "
          "run folder\n",
          static_cast<unsigned long long>(as_.next_tick()),
          static_cast<unsigned long long>(d->from - 1));
    }
    as_.skip_to(d->from, kGapWhy);
  }

  // One pass of the loop: what arrived goes to the journal and the record. false: the loop ends
  // (why_unfinished_ says why).
  bool listen() {
    if (g_stop_signal != 0) {
      why_unfinished_ = std::string("the supervisor was stopped by ") +
                        (g_stop_signal == SIGINT ? "SIGINT (interrupted)" : "SIGTERM") +
                        " at tick " + std::to_string(as_.next_tick());
      std::fprintf(stderr, "supervisor: %s: writing the run folder with what was logged\n",
                   why_unfinished_.c_str());
      return false;
    }
    const std::uint64_t gen = inbox_->generation();
    const app::Inbox::Pumped& in = inbox_->pump();
    if (o_.common.mode == app::TimeMode::kRealtime) {
      // A false loss heals in real time (docs/network.md): an agent heard again is back in the
      // record from the tick of that sample.
      for (const auto& [id, tick] : in.heard) {
        if (inbox_->watch().lost(id)) {
          inbox_->watch().revive(id);
          as_.rejoin(id, tick);
          std::printf("BACK agent %u heard again at its tick %llu\n", id,
                      static_cast<unsigned long long>(tick));
        }
      }
    }
    for (const msg::AgentState& m : in.released.agent_states) {
      journal_->add(m);
      log_state(m);
      if (m.rejoin_agent() != guidance::kNoAgent) {
        inbox_->watch().revive(m.rejoin_agent());
      }
      resume_.on_sample(m.agent_id(), m.tick(), app::seconds_since(t0_));
    }
    if (!in.released.radar_tracks.empty()) {  // the counts are totals: the newest frame has them
      rejects_.note("radar", transport::from_msg(in.released.radar_tracks.back()).gate_rejects);
    }
    for (const msg::GroupDecision& m : in.released.group_decisions) {
      // Real-time leaders repeat their decisions (docs/network.md): only a change counts.
      const transport::GroupDecisionValues v = transport::from_msg(m);
      const membership::DecisionKey key = membership::key_of(v.group);
      const auto [last, added] = last_decision_.try_emplace(v.group.id, key);
      if (!added && last->second == key) {
        continue;
      }
      last->second = key;
      timing_.count_group_decision();
      if (!o_.quiet) {
        std::printf("DECISION t=%.2f %s\n", v.t, membership::describe(key).c_str());
      }
    }
    for (const msg::Event& m : in.released.events) {
      journal_->add(m);
      log_event(m);
    }
    resume_if_ready();
    if (!in.released.agent_states.empty() || !in.released.events.empty()) {
      journal_->flush();
    }
    if (!journal_->error().empty()) {
      // The journal cannot be written (a full disk): said once; the partial journal goes, and
      // the run ends: what it logged could no longer be kept safe.
      std::fprintf(stderr, "supervisor: %s: ending the run\n", journal_->error().c_str());
      journal_->remove();
      return false;
    }
    // A lost agent is no longer expected from its last sample on: its rows end there.
    for (const membership::Loss& l : in.losses) {
      as_.mark_lost(l.id, l.last_tick);
      std::printf("LOST agent %u (%s)\n", l.id, membership::describe_silence(l).c_str());
    }
    as_.flush();
    report_reader();
    print_new_events();
    print_status();
    if (in.received > 0) {
      last_sample_ = app::Clock::now();
      return true;
    }
    if (app::seconds_since(last_sample_) > o_.common.stall_timeout_s) {
      // What the agent_state reader saw, to tell a discovery problem (a writer never matched)
      // from lost or rejected samples.
      char text[512];
      std::snprintf(text, sizeof text,
                    "nothing received for %g s at tick %llu (agent_state reader: %s)",
                    o_.common.stall_timeout_s, static_cast<unsigned long long>(as_.next_tick()),
                    inbox_->tally().describe().c_str());
      std::fprintf(stderr, "supervisor: %s: ending the run\n", text);
      why_unfinished_ = text;
      return false;
    }
    // A tick brings one state per agent still flying: wake once per tick, not per sample (the
    // supervisor shares the cores with the swarm it watches). Events wake it at once.
    std::uint64_t flying = 0;
    for (const guidance::AgentSpec& a : ls_.s.agents) {
      flying += as_.expected(a.id) ? 1U : 0U;
    }
    inbox_->wait(gen, std::chrono::milliseconds(200), std::max<std::uint64_t>(1, flying));
    return true;
  }

  // Says once when the agent_state reader has matched every agent's writer (a start-up stall is
  // then not a discovery problem), and at once when DDS reports agent-state samples lost: they
  // never reach the record, so it will stall at their tick.
  void report_reader() {
    const app::ReaderTally& t = inbox_->tally();
    if (!said_matched_ && t.writers_matched >= static_cast<int>(ls_.s.agents.size())) {
      said_matched_ = true;
      std::printf("supervisor: the agent_state writers of all %zu agents matched\n",
                  ls_.s.agents.size());
      std::fflush(stdout);
    }
    if (t.samples_lost > lost_said_) {
      lost_said_ = t.samples_lost;
      std::fprintf(stderr,
                   "supervisor: %d agent-state samples lost so far (gone from their writers' "
                   "history before they reached this reader): the record stops at the first\n",
                   t.samples_lost);
    }
  }

  void print_new_events() {
    const std::vector<sim::EventRecord>& log = as_.record().events;
    for (; events_seen_ < log.size(); ++events_seen_) {
      const sim::EventRecord& e = log[events_seen_];
      if (!o_.quiet || e.type.find("violation") != std::string::npos) {
        std::printf("EVENT %s t=%.2f group=%u leader=%u %s\n", e.type.c_str(), e.t, e.group,
                    e.leader, e.detail.c_str());
      }
    }
  }

  void print_status() {
    if (o_.quiet || app::seconds_since(last_status_) < 1.0) {
      return;
    }
    last_status_ = app::Clock::now();
    char min_text[32] = "none yet";
    if (as_.min_obstacle_distance() < 1e299) {
      std::snprintf(min_text, sizeof min_text, "%.1f m", as_.min_obstacle_distance());
    }
    std::printf(
        "supervisor: tick %llu (t=%.1f s), min obstacle distance so far %s, %zu violation "
        "ticks\n",
        static_cast<unsigned long long>(as_.next_tick()),
        static_cast<double>(as_.next_tick()) * ls_.s.dt, min_text, as_.violation_ticks());
    std::fflush(stdout);
  }

  int finish() {
    const bool stopped_early = !as_.finished();
    if (stopped_early && why_unfinished_.empty()) {
      why_unfinished_ = "the record ended early";
    }
    sim::RunRecord rec = as_.finish(why_unfinished_);
    rec.timing = timing_.report();
    rejects_.note("supervisor", inbox_->gate().rejects());
    rec.rejects = rejects_.report();
    const bool realtime = o_.common.mode == app::TimeMode::kRealtime;
    for (const Gap& g : as_.gaps()) {
      std::fprintf(stderr, "supervisor: gap: agent %u, ticks %llu..%llu missing\n", g.agent,
                   static_cast<unsigned long long>(g.from_tick),
                   static_cast<unsigned long long>(g.to_tick));
      if (realtime) {
        // Real time that cannot keep up is a measurement (docs/network.md#overload): the
        // supervisor's reader fell behind the writers' keep-last histories; the record says so.
        sim::EventRecord e;
        e.type = "samples_lost";
        e.tick = g.from_tick;
        e.t = static_cast<double>(g.from_tick) * ls_.s.dt;
        e.agent = g.agent;
        e.detail = "ticks " + std::to_string(g.from_tick) + ".." + std::to_string(g.to_tick) +
                   ": the supervisor fell behind (samples lost: " + inbox_->tally().describe() +
                   ")";
        rec.events.push_back(e);
      }
    }
    if (!journal_->error().empty()) {
      std::fprintf(stderr, "supervisor: no run folder written to %s\n", o_.out.c_str());
      return app::kExitInternal;
    }
    sim::write_run_folder(o_.out, rec, scenario::to_yaml(ls_.s),
                          {.plots = o_.plots, .overwrite = o_.force});
    journal_->remove();  // the run folder has everything now
    const nlohmann::json summary = sim::summarize(rec);
    if (!o_.quiet) {
      std::cout << sim::text_summary(summary);
      std::cout << "run folder: " << o_.out << "\n";
    }
    if (stopped_early) {
      return g_stop_signal != 0 ? app::kExitSignalBase + static_cast<int>(g_stop_signal)
                                : app::kExitInternal;
    }
    if (!as_.gaps().empty() && !realtime) {
      return app::kExitInternal;  // lockstep never loses a sample: a hole is a bug
    }
    return summary.at("overall").at("violations").get<long>() > 0 ? app::kExitViolation
                                                                  : app::kExitOk;
  }

  const SupervisorOptions o_;
  const app::LoadedScenario ls_;
  const std::string journal_file_;
  RecordAssembler as_;
  TimingReport timing_;
  RejectReport rejects_;
  ResumePlan resume_;
  std::optional<SafeJournal> journal_;
  std::optional<transport::Participant> part_;
  std::optional<app::Inbox> inbox_;
  const app::Clock::time_point t0_ = app::Clock::now();
  app::Clock::time_point last_status_{};
  app::Clock::time_point last_sample_{};
  std::size_t events_seen_ = 0;
  bool said_matched_ = false;
  int lost_said_ = 0;
  std::map<guidance::GroupId, membership::DecisionKey> last_decision_;  // per group, the last
  std::string why_unfinished_;  // why the loop ended before the record did
};

}  // namespace

int run_supervisor(const SupervisorOptions& o) {
  SupervisorProcess p(o);
  return p.run();
}

}  // namespace skein::supervisor
