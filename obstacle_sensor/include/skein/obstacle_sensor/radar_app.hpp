// `skein radar --scenario FILE …`: the simulated radar as its own process. From every agent
// state of tick k it computes that agent's tracks of tick k (ζ, obstacle position, velocity and
// radius; seeded range noise and dropouts from the scenario) with the same pure function the
// reference simulator uses, and publishes them in a RadarTrack frame: in lockstep one frame per
// tick with every live agent, in real time one per wake-up (FrameAssembler).
#pragma once

#include "skein/app/options.hpp"

namespace skein::obstacle_sensor {

struct RadarOptions {
  app::CommonOptions common;
  bool expect_supervisor = true;
};

int run_radar(const RadarOptions& o);

}  // namespace skein::obstacle_sensor
