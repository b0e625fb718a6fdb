// Finding and loading transport/qos/skein_profiles.xml.
//
// Precedence (STYLE.md §2.4: QoS lives in a Fast DDS XML profile):
//   1. FASTRTPS_DEFAULT_PROFILES_FILE set and not empty: Fast DDS loads that file itself and
//      Skein loads nothing; the file must define every profile of topic_names.hpp.
//   2. otherwise the file given to the Participant (ParticipantOptions::profiles_file), or
//   3. profiles_path(): SKEIN_QOS_FILE, else the installed copy, else the source tree's copy.
#pragma once

#include <string>

namespace skein::transport {

// Where skein_profiles.xml is: $SKEIN_QOS_FILE when set (it must exist), else
// <prefix>/share/skein/qos/skein_profiles.xml when it exists, else the source tree's
// transport/qos/skein_profiles.xml. Throws std::runtime_error naming every path tried.
std::string profiles_path();

struct LoadedProfiles {
  std::string file;       // the XML file the profiles come from
  bool from_env = false;  // true: FASTRTPS_DEFAULT_PROFILES_FILE (loaded by Fast DDS itself)
};

// Makes the profiles known to the DomainParticipantFactory, following the precedence above.
// file empty: profiles_path(). Loading the same file again is harmless. Throws
// std::runtime_error when the file is missing or Fast DDS rejects it.
LoadedProfiles load_profiles(const std::string& file = {});

}  // namespace skein::transport
