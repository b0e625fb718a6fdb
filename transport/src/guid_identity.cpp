#include "skein/transport/guid_identity.hpp"

#include <algorithm>
#include <charconv>

namespace skein::transport {

std::string_view participant_of(std::string_view guid) { return guid.substr(0, guid.find('|')); }

std::optional<PrefixBytes> prefix_bytes_of(std::string_view guid) {
  const std::string_view prefix = participant_of(guid);
  PrefixBytes bytes{};
  std::size_t at = 0;
  for (std::size_t byte = 0; byte < bytes.size(); ++byte) {
    const std::size_t end = std::min(prefix.find('.', at), prefix.size());
    const std::string_view hex = prefix.substr(at, end - at);
    unsigned value = 0;
    const auto [p, ec] = std::from_chars(hex.data(), hex.data() + hex.size(), value, 16);
    if (ec != std::errc{} || p != hex.data() + hex.size() || hex.empty() || value > 0xFF) {
      return std::nullopt;
    }
    bytes[byte] = static_cast<std::uint8_t>(value);
    at = end + 1;
    if (byte < 11 && end >= prefix.size()) {
      return std::nullopt;
    }
  }
  return bytes;
}

std::uint32_t participant_id_of(const PrefixBytes& prefix) {
  std::uint32_t id = 0;
  for (unsigned i = 0; i < 4; ++i) {
    id |= static_cast<std::uint32_t>(prefix[8 + i]) << (8U * i);
  }
  return id;
}

std::optional<std::uint32_t> participant_id_of(std::string_view guid) {
  const auto bytes = prefix_bytes_of(guid);
  return bytes ? std::optional<std::uint32_t>(participant_id_of(*bytes)) : std::nullopt;
}

bool identity_matches(const PrefixBytes& prefix, const IdentityBits& expected) {
  return std::equal(expected.begin(), expected.begin() + 5, prefix.begin()) &&
         (expected[5] & 0xFEU) == (prefix[5] & 0xFEU);
}

bool identity_matches(std::string_view guid, const IdentityBits& expected) {
  const auto bytes = prefix_bytes_of(guid);
  return bytes && identity_matches(*bytes, expected);
}

}  // namespace skein::transport
