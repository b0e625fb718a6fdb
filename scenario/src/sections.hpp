// Internal to skein_scenario: the keys of every section of the file, in file order, with their
// units and ranges. Each visit_*() runs with a Reader (loading) or a Writer (to_yaml()), so the
// loader and the canonical form can never disagree on a key. docs/scenario-reference.md documents
// the same list; tests/unit/scenario/reference_doc_test.cpp fails when the two disagree.
#pragma once

#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "yaml_io.hpp"

#include "skein/guidance/params.hpp"
#include "skein/guidance/types.hpp"
#include "skein/scenario/faults.hpp"
#include "skein/scenario/network.hpp"
#include "skein/scenario/scenario.hpp"

namespace skein::scenario::internal {

inline constexpr int kMaxAgents = 256;  // the most agents of a scenario (the IDL bounds match)
inline constexpr double kMaxDuration = 36000.0;  // time.duration_s, and other durations [s]

inline const std::vector<std::pair<std::string_view, std::string>>& shape_options() {
  static const std::vector<std::pair<std::string_view, std::string>> kOptions = {
      {"v", "v"}, {"custom", "custom"}};
  return kOptions;
}

inline const std::vector<std::pair<std::string_view, guidance::ExitRule>>& exit_rule_options() {
  static const std::vector<std::pair<std::string_view, guidance::ExitRule>> kOptions = {
      {"conflict_cleared", guidance::ExitRule::kConflictCleared},
      {"zeta_only", guidance::ExitRule::kZetaOnly}};
  return kOptions;
}

inline const std::vector<std::pair<std::string_view, guidance::AvoidanceLaw>>& law_options() {
  static const std::vector<std::pair<std::string_view, guidance::AvoidanceLaw>> kOptions = {
      {"dg_boundary_layer", guidance::AvoidanceLaw::kDgBoundaryLayer},
      {"heading_hold", guidance::AvoidanceLaw::kHeadingHold}};
  return kOptions;
}

// S is Scenario (Reader) or const Scenario (Writer); likewise for the other structs.

template <typename V, typename S>
void visit_time(V& v, S& s) {
  v.number("dt_s", s.dt, Range::closed(kMinDt, 0.1));
  v.number("duration_s", s.duration, Range::open_closed(0.0, kMaxDuration));
  v.boolean("stop_when_arrived", s.stop_when_arrived);
}

// GUIDANCE.md §2.3. The order v_min ≤ v_cruise ≤ v_max is checked by the loader.
template <typename V, typename L>
void visit_vehicle(V& v, L& p) {
  v.number("v_cruise_mps", p.v_cruise, Range::open_closed(0.0, kMaxSpeed));
  v.number("v_min_mps", p.v_min, Range::open_closed(0.0, kMaxSpeed));
  v.number("v_max_mps", p.v_max, Range::open_closed(0.0, kMaxSpeed));
  v.number("tau_v_s", p.tau_v, Range::open_closed(0.0, kMaxTimeConstant));
  v.number("a_x_max_mps2", p.a_x_max, Range::open_closed(0.0, kMaxAcceleration));
  v.number("tau_psi_s", p.tau_psi, Range::open_closed(0.0, kMaxTimeConstant));
  v.number("tau_gamma_s", p.tau_gamma, Range::open_closed(0.0, kMaxTimeConstant));
  v.number("omega_max_radps", p.omega_max, Range::open_closed(0.0, kMaxRate));
  v.number("a_lat_max_mps2", p.a_lat_max, Range::open_closed(0.0, kMaxAcceleration));
  v.angle_deg("gamma_max_deg", p.gamma_max, Range::open(0.0, 90.0));
  v.number("q_max_radps", p.q_max, Range::open_closed(0.0, kMaxRate));
}

template <typename V, typename F>
void visit_formation(V& v, F& f) {
  v.choice("shape", f.shape, shape_options());
  v.integer("count", f.count, 1, kMaxAgents);
  v.angle_deg("half_angle_deg", f.half_angle, Range::open(0.0, 90.0));
  v.number("spacing_m", f.spacing, Range::open_closed(0.0, kMaxLength));
  v.vector3("leader_start_m", f.leader_start_W, kMaxCoordinate);
  v.angle_deg("heading_deg", f.heading, Range::closed(-360.0, 360.0));
}

// One entry of the formations: list: the keys of formation:, and the goal of its leader.
template <typename V, typename F>
void visit_listed_formation(V& v, F& f) {
  visit_formation(v, f.formation);
  v.vector3("goal_m", f.goal_W, kMaxCoordinate);
}

// with_position false: the formations: list gives the goals (goal.position_m is not written).
template <typename V, typename S>
void visit_goal(V& v, S& s, bool with_position = true) {
  if (with_position) v.vector3("position_m", s.goal_W, kMaxCoordinate);
  v.number("arrival_radius_m", s.guidance.goal.arrival_radius, Range::open_closed(0.0, kMaxLength));
  v.number("gain_k_g_per_s", s.guidance.goal.gain_k_g, Range::open_closed(0.0, kMaxGain));
}

template <typename V, typename O>
void visit_obstacle(V& v, O& o) {
  v.vector3("position_m", o.p0_W, kMaxCoordinate);
  v.vector3("velocity_mps", o.v_W, kMaxSpeed);
  v.number("safety_radius_m", o.safety_radius, Range::open_closed(0.0, kMaxLength));
}

// GUIDANCE.md §3–§6, §8.
template <typename V, typename A>
void visit_avoidance(V& v, A& p) {
  v.number("guidance_margin", p.eps_g, Range::closed(0.0, 1.0));
  v.number("recognition_range_m", p.recognition_range, Range::open_closed(0.0, kMaxRange));
  v.number("exit_margin", p.exit_margin, Range::closed(1.0, kMaxGain));
  v.number("gain_k_per_s", p.gain_k, Range::open_closed(0.0, kMaxGain));
  v.number("boundary_layer_rad", p.boundary_layer, Range::open_closed(0.0, 1.0));
  v.number("d0_margin", p.eps_d, Range::open_closed(0.0, 1.0));
  v.number("inside_gain", p.c_in, Range::closed(0.0, kMaxGain));
  v.boolean("split_enabled", p.split_enabled);
  v.choice("exit_rule", p.exit_rule, exit_rule_options());
  v.choice("law", p.law, law_options());
  v.number("dwell_s", p.dwell, Range::closed(0.0, kMaxDuration));
  v.boolean("vertical_enabled", p.vertical_enabled);
  v.number_or_null("altitude_floor_m", p.altitude_floor, -std::numeric_limits<double>::infinity(),
                   Range::closed(-kMaxCoordinate, kMaxCoordinate));
}

// GUIDANCE.md §9.
template <typename V, typename K>
void visit_formation_keeping(V& v, K& p) {
  v.number("k_f_per_s", p.k_f, Range::closed(0.0, kMaxGain));
  v.number("dv_max_mps", p.dv_max, Range::closed(0.0, kMaxSpeed));
  v.number("k_h_per_s", p.k_h, Range::open_closed(0.0, kMaxGain));
  v.number("k_z_per_s", p.k_z, Range::closed(0.0, kMaxGain));
}

template <typename V, typename R>
void visit_radar(V& v, R& r) {
  v.number("range_noise_sigma_m", r.range_noise_sigma, Range::closed(0.0, kMaxLength));
  v.number("dropout_probability", r.dropout_probability, Range::closed_open(0.0, 1.0));
  v.unsigned64("seed", r.seed);
}

template <typename V, typename S>
void visit_safety(V& v, S& s) {
  v.number("min_inter_agent_m", s.min_inter_agent, Range::closed(0.0, kMaxLength));
}

// Agent-to-agent separation (guidance::SeparationParams, docs/architecture.md). to_yaml() writes
// the section only when it differs from the defaults, so the hash of a file without it is the one
// it had before the section existed.
template <typename V, typename P>
void visit_separation(V& v, P& p) {
  v.boolean("enabled", p.enabled);
  v.number("radius_m", p.radius, Range::open_closed(0.0, kMaxLength));
  v.number("horizon_s", p.horizon, Range::open_closed(0.0, 600.0));
  v.number("tie_band_rad", p.tie_band, Range::closed_open(0.0, guidance::kPi / 2.0));
  v.boolean("same_group", p.same_group);
}

// One item of faults.plan: its canonical text in the file. The order rules over the whole plan
// (check_fault_plan) and the sort by time are applied by the loader after reading.
struct FaultCodec {
  int agent_count = 0;  // N: agent targets must be 1..N
  Fault parse(const std::string& text) const { return parse_fault(text, agent_count); }
  static std::string format(const Fault& f) { return to_string(f); }
};

// agent_count is the number of agents N (formation.count, the agents: entries with shape custom,
// or the sum over formations:).
template <typename V, typename F>
void visit_faults(V& v, F& f, int agent_count) {
  v.number("lease_s", f.lease_s, Range::open_closed(0.05, 60.0));
  v.number("radar_hold_s", f.radar_hold_s, Range::closed(0.0, 600.0));
  v.text_list("plan", f.plan, FaultCodec{agent_count});
}

inline const std::vector<std::pair<std::string_view, JitterShape>>& jitter_options() {
  static const std::vector<std::pair<std::string_view, JitterShape>> kOptions = {
      {"uniform", JitterShape::kUniform}, {"normal", JitterShape::kNormal}};
  return kOptions;
}

// One link (docs/network.md): the network: section itself (the default of every stream), each
// stream's section, and each pairs: item read these keys; absent keys keep what they inherit.
template <typename V, typename L>
void visit_link(V& v, L& l) {
  v.number("delay_s", l.delay_s, Range::closed(0.0, 60.0));
  v.number("jitter_s", l.jitter_s, Range::closed(0.0, 60.0));
  v.choice("jitter", l.jitter_shape, jitter_options());
  v.number("loss", l.loss, Range::closed(0.0, 1.0));
  v.number("ge_p", l.ge_p, Range::closed(0.0, 1.0));
  v.number("ge_r", l.ge_r, Range::closed(0.0, 1.0));
  v.number("ge_loss_bad", l.ge_loss_bad, Range::closed(0.0, 1.0));
  v.number("ge_loss_good", l.ge_loss_good, Range::closed(0.0, 1.0));
  v.number("range_d0_m", l.range_d0_m, Range::closed(0.0, kMaxRange));
  v.number_or_null("range_dmax_m", l.range_dmax_m, std::numeric_limits<double>::infinity(),
                   Range::open_closed(0.0, kMaxRange));
  v.number("duplicate", l.duplicate, Range::closed(0.0, 1.0));
  v.number("reorder", l.reorder, Range::closed(0.0, 1.0));
}

// pairs: items name their stream, or all of them (index −1).
inline const std::vector<std::pair<std::string_view, int>>& pair_stream_options() {
  static const std::vector<std::pair<std::string_view, int>> kOptions = {
      {"all", -1}, {"agent_state", 0}, {"radar_track", 1}, {"group_decision", 2}, {"event", 3}};
  return kOptions;
}

}  // namespace skein::scenario::internal
