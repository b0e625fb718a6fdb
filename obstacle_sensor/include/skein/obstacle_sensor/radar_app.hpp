// `skein radar --scenario FILE …`: the simulated radar as its own process. For every agent
// state of tick k it publishes that agent's RadarTrack of tick k (ζ, obstacle position,
// velocity and radius; seeded range noise and dropouts from the scenario), computed with the
// same pure function the reference simulator uses.
#pragma once

#include "skein/app/app_common.hpp"

namespace skein::obstacle_sensor {

struct RadarOptions {
  app::CommonOptions common;
  bool expect_supervisor = true;
};

int run_radar(const RadarOptions& o);

}  // namespace skein::obstacle_sensor
