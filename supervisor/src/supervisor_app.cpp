#include "skein/supervisor/supervisor_app.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <variant>
#include <vector>

#include "skein/agent/decision_check.hpp"
#include "skein/agent/peer_watch.hpp"
#include "skein/sim/output_paths.hpp"
#include "skein/sim/plots.hpp"
#include "skein/sim/run_folder.hpp"
#include "skein/sim/summary.hpp"
#include "skein/supervisor/record_assembler.hpp"
#include "skein/supervisor/timing_report.hpp"
#include "skein/transport/journal.hpp"

namespace skein::supervisor {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

SampleTiming timing_from_msg(const msg::AgentState& m) {
  SampleTiming t;
  t.agent = m.agent_id();
  t.tick = m.tick();
  t.publish_ns = m.publish_time_ns();
  t.final = m.last_sample();
  t.state_age_us.assign(m.state_age_us().begin(), m.state_age_us().end());
  t.track_age_us = m.track_age_us();
  t.stale_states = m.stale_states();
  t.lateness_us = m.tick_lateness_us();
  t.deadline_missed = m.deadline_missed();
  t.decision_mismatches = m.decision_mismatches();
  return t;
}

// A resumed supervisor: where the record goes on. The first sample heard from each agent (its
// writer's transient-local history comes first) bounds what can still be logged; the largest of
// them is the first tick every agent can still complete.
struct Resume {
  bool pending = false;
  std::map<guidance::AgentId, std::uint64_t> first_tick;
  Clock::time_point first_heard{};
};

// How long a resumed supervisor waits to hear every agent before deciding where to go on: an
// agent that is not heard from within it died while no supervisor ran.
constexpr double kResumeListenS = 2.0;

}  // namespace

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

}  // namespace

int run_supervisor(const SupervisorOptions& o) {
  const app::LoadedScenario ls = app::load(o.common);
  if (o.plots && !sim::gnuplot_available()) {
    std::fprintf(stderr, "supervisor: gnuplot not found: install gnuplot-nox or pass --no-plots\n");
    return 2;
  }
  prepare_output(o.out, o.force, o.resume, o.common.scenario_path);
  const std::string journal_file = journal_path(o.out);
  // SIGINT (Ctrl-C) and SIGTERM (the launcher stopping the run) end the loop: the run folder is
  // written with what was logged, marked incomplete.
  g_stop_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  transport::JournalContents replay;
  if (o.resume) {
    replay = transport::read_journal(journal_file);  // throws naming the file and offset
  }
  std::optional<transport::JournalWriter> journal;
  journal.emplace(journal_file, o.resume);
  transport::Participant part = app::make_participant(o.common, "supervisor", 0);
  auto wake = std::make_shared<transport::WakeSignal>();
  transport::Reader<msg::AgentState> states_r = app::make_state_reader(part, ls, wake);
  agent::PeerWatch watch(app::agent_ids(ls.s));
  app::ReaderTally tally;
  transport::Reader<msg::Event> events_r = part.make_reader<msg::Event>({.wake = wake});
  transport::Reader<msg::GroupDecision> decisions_r =
      part.make_reader<msg::GroupDecision>({.max_instances = 64, .wake = wake});
  transport::ReceiveGate gate(app::gate_config(ls), app::reject_logger("supervisor"));
  RecordAssembler as(ls.s);
  TimingReport timing(
      TimingSetup{app::to_string(o.common.mode), ls.s.dt, o.common.speedup, o.launched_at_ns});

  auto log_state = [&](const msg::AgentState& m) {
    const agent::PeerState p = app::peer_from_msg(m);
    if (p.rejoin_agent != guidance::kNoAgent) {  // a lost agent is back from that tick on
      as.rejoin(p.rejoin_agent, p.rejoin_tick);
    }
    as.add_state(p);
    timing.add(timing_from_msg(m));
  };
  auto log_event = [&](const msg::Event& m) {
    std::uint32_t index = 0;
    const sim::EventRecord e = app::event_from_msg(m, &index);
    as.add_event(e.tick, index, e, index >= app::kFaultEventIndexBase);
  };
  const std::string gap_why = "the supervisor was down";
  Resume resume;
  if (o.resume) {
    // The journal was validated when it was written: straight to the record, in its order.
    std::size_t n_states = 0;
    for (const transport::JournalRecord& r : replay.records) {
      if (const auto* m = std::get_if<msg::AgentState>(&r)) {
        log_state(*m);
        ++n_states;
      } else if (const auto* e = std::get_if<msg::Event>(&r)) {
        log_event(*e);
      } else {
        const auto& g = std::get<transport::JournalGap>(r);
        as.flush();
        as.skip_to(g.last_tick + 1, gap_why);
      }
    }
    as.flush();
    resume.pending = true;
    std::printf(
        "supervisor: resumed from %s: %zu records (%zu states), record complete up to tick "
        "%llu%s\n",
        journal_file.c_str(), replay.records.size(), n_states,
        static_cast<unsigned long long>(as.next_tick()),
        replay.truncated_bytes > 0 ? "; a last record cut short was dropped" : "");
    std::fflush(stdout);
  }

  std::vector<transport::Sample<msg::AgentState>> states;
  std::vector<transport::Sample<msg::Event>> events;
  std::vector<transport::Sample<msg::GroupDecision>> decisions;
  const Clock::time_point t_start = Clock::now();
  Clock::time_point last_status = t_start;
  Clock::time_point last_sample = t_start;
  std::size_t events_seen = 0;
  std::string why_unfinished;  // why the loop ended before the record did
  std::string journal_error;   // the first failure to write the journal
  auto journaled = [&](const auto& record) {
    if (journal_error.empty()) {
      try {
        journal->add(record);
      } catch (const transport::JournalError& e) {
        journal_error = e.what();
      }
    }
  };
  while (!as.finished()) {
    if (g_stop_signal != 0) {
      why_unfinished = std::string("the supervisor was stopped by ") +
                       (g_stop_signal == SIGINT ? "SIGINT (interrupted)" : "SIGTERM") +
                       " at tick " + std::to_string(as.next_tick());
      std::fprintf(stderr, "supervisor: %s: writing the run folder with what was logged\n",
                   why_unfinished.c_str());
      break;
    }
    const std::uint64_t gen = wake->generation();
    states.clear();
    events.clear();
    decisions.clear();
    states_r.drain(states);
    events_r.drain(events);
    decisions_r.drain(decisions);
    const transport::GateTime now{as.next_tick(), seconds_since(t_start)};
    for (const auto& s : states) {
      if (gate.accept(s.msg, now).accepted() && !s.msg.rejoin_request()) {
        watch.on_sample(s.msg.agent_id(), s.writer_guid, s.msg.tick(), s.msg.publish_time_ns(),
                        s.msg.last_sample());
      }
    }
    const std::vector<agent::Loss> losses = app::take_losses(states_r, watch, &tally);
    for (const auto& e : events) {
      gate.accept(e.msg, now);
    }
    for (const auto& d : decisions) {
      gate.accept(d.msg, now);
    }
    transport::Released released;
    gate.release(now, released);
    for (const msg::AgentState& m : released.agent_states) {
      journaled(m);
      log_state(m);
      if (m.rejoin_agent() != guidance::kNoAgent) {
        watch.revive(m.rejoin_agent());
      }
      if (resume.pending) {
        if (resume.first_tick.empty()) {
          resume.first_heard = Clock::now();
        }
        resume.first_tick.try_emplace(m.agent_id(), m.tick());
      }
    }
    for (const msg::GroupDecision& m : released.group_decisions) {
      timing.count_group_decision();
      if (!o.quiet) {
        const transport::GroupDecisionValues v = transport::from_msg(m);
        std::printf("DECISION t=%.2f %s\n", v.t, agent::describe(agent::key_of(v.group)).c_str());
      }
    }
    for (const msg::Event& m : released.events) {
      journaled(m);
      log_event(m);
    }
    if (resume.pending && !resume.first_tick.empty()) {
      std::vector<guidance::AgentId> unheard;
      for (const guidance::AgentSpec& a : ls.s.agents) {
        if (as.expected(a.id) && resume.first_tick.count(a.id) == 0) {
          unheard.push_back(a.id);
        }
      }
      if (unheard.empty() || seconds_since(resume.first_heard) > kResumeListenS) {
        std::uint64_t from = as.next_tick();
        for (const auto& [id, k] : resume.first_tick) {
          (void)id;
          from = std::max(from, k);
        }
        for (guidance::AgentId id : unheard) {
          std::printf(
              "supervisor: agent %u not heard since the restart: its rows end at tick %llu\n", id,
              static_cast<unsigned long long>(from));
          as.mark_lost(id, from);
        }
        if (from > as.next_tick()) {
          journaled(transport::JournalGap{as.next_tick(), from - 1});
          std::printf(
              "supervisor: ticks %llu..%llu were flown while no supervisor ran: named "
              "missing in the run folder\n",
              static_cast<unsigned long long>(as.next_tick()),
              static_cast<unsigned long long>(from - 1));
        }
        as.skip_to(from, gap_why);
        resume.pending = false;
      }
    }
    if (journal_error.empty() && (!released.agent_states.empty() || !released.events.empty())) {
      try {
        journal->flush();
      } catch (const transport::JournalError& e) {
        journal_error = e.what();
      }
    }
    if (!journal_error.empty()) {
      // The journal cannot be written (a full disk): said once; the partial journal goes, and
      // the run ends: what it logged could no longer be kept safe.
      std::fprintf(stderr, "supervisor: %s: ending the run\n", journal_error.c_str());
      journal.reset();
      std::error_code rm_ec;
      std::filesystem::remove(journal_file, rm_ec);
      break;
    }
    // A lost agent is no longer expected from its last sample on: its rows end there.
    for (const agent::Loss& l : losses) {
      as.mark_lost(l.id, l.last_tick);
      std::printf("LOST agent %u after its sample of tick %llu (silent %.0f ms)\n", l.id,
                  static_cast<unsigned long long>(l.last_tick),
                  static_cast<double>(l.silence_ns) / 1e6);
    }
    as.flush();
    const std::vector<sim::EventRecord>& log = as.record().events;
    for (; events_seen < log.size(); ++events_seen) {
      const sim::EventRecord& e = log[events_seen];
      if (!o.quiet || e.type.find("violation") != std::string::npos) {
        std::printf("EVENT %s t=%.2f group=%u leader=%u %s\n", e.type.c_str(), e.t, e.group,
                    e.leader, e.detail.c_str());
      }
    }
    if (!states.empty() || !events.empty() || !decisions.empty()) {
      last_sample = Clock::now();
    }
    if (!o.quiet && seconds_since(last_status) >= 1.0) {
      last_status = Clock::now();
      char min_text[32] = "none yet";
      if (as.min_obstacle_distance() < 1e299) {
        std::snprintf(min_text, sizeof min_text, "%.1f m", as.min_obstacle_distance());
      }
      std::printf(
          "supervisor: tick %llu (t=%.1f s), min obstacle distance so far %s, %zu "
          "violation ticks\n",
          static_cast<unsigned long long>(as.next_tick()),
          static_cast<double>(as.next_tick()) * ls.s.dt, min_text, as.violation_ticks());
      std::fflush(stdout);
    }
    if (seconds_since(last_sample) > o.common.stall_timeout_s) {
      // What the agent_state reader saw, to tell a discovery problem (a writer never matched)
      // from lost or rejected samples.
      char text[512];
      std::snprintf(text, sizeof text,
                    "nothing received for %g s at tick %llu (agent_state reader: %s)",
                    o.common.stall_timeout_s, static_cast<unsigned long long>(as.next_tick()),
                    tally.describe().c_str());
      std::fprintf(stderr, "supervisor: %s: ending the run\n", text);
      why_unfinished = text;
      break;
    }
    if (states.empty() && events.empty() && decisions.empty()) {
      // A tick brings one state per agent still flying: wake once per tick, not per sample
      // (the supervisor shares the cores with the swarm it watches). Events wake it at once.
      std::uint64_t flying = 0;
      for (const guidance::AgentSpec& a : ls.s.agents) {
        flying += as.expected(a.id) ? 1U : 0U;
      }
      wake->wait_for_change(gen, std::chrono::milliseconds(200),
                            std::max<std::uint64_t>(1, flying));
    }
  }
  const bool stopped_early = !as.finished();
  if (stopped_early && why_unfinished.empty()) {
    why_unfinished = "the record ended early";
  }
  sim::RunRecord rec = as.finish(why_unfinished);
  rec.timing = timing.report();
  for (const Gap& g : as.gaps()) {
    std::fprintf(stderr, "supervisor: gap: agent %u, ticks %llu..%llu missing\n", g.agent,
                 static_cast<unsigned long long>(g.from_tick),
                 static_cast<unsigned long long>(g.to_tick));
  }
  if (!journal_error.empty()) {
    std::fprintf(stderr, "supervisor: no run folder written to %s\n", o.out.c_str());
    return 1;
  }
  journal.reset();
  sim::WriteOptions wo;
  wo.plots = o.plots;
  wo.overwrite = o.force;
  sim::write_run_folder(o.out, rec, scenario::to_yaml(ls.s), wo);
  std::error_code ec;
  std::filesystem::remove(journal_file, ec);  // the run folder has everything now
  const nlohmann::json summary = sim::summarize(rec);
  if (!o.quiet) {
    std::cout << sim::text_summary(summary);
    std::cout << "run folder: " << o.out << "\n";
  }
  if (stopped_early) {
    return g_stop_signal != 0 ? 128 + static_cast<int>(g_stop_signal) : 1;
  }
  if (!as.gaps().empty()) {
    return 1;
  }
  return summary.at("overall").at("violations").get<long>() > 0 ? 3 : 0;
}

}  // namespace skein::supervisor
