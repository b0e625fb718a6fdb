// Who a DDS endpoint belongs to, read from its GUID as text ("<prefix>|<entity>",
// detail::guid_string): its participant, the RTPS participant id Fast DDS 2.9 writes into the
// prefix, or (DDS Security) the bits of the authenticated identity it starts with. Pure string
// work, no DDS: the receive gate checks who may speak for whom with it, and a role checks which
// of the swarm's readers its writer matched (app::ReaderSeats).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace skein::transport {

// The first 47 bits of a participant's GUID prefix under PKI-DH, from its certificate's subject
// (security::guid_prefix_bits); the low bit of the last byte is not theirs.
using IdentityBits = std::array<std::uint8_t, 6>;

// The participant of an endpoint: its GUID's prefix.
std::string_view participant_of(std::string_view guid);
// The 12 bytes of the prefix ("01.0f.h.h.p.p.p.p.i0.i1.i2.i3|e.e.e.e"); nullopt: not a GUID.
using PrefixBytes = std::array<std::uint8_t, 12>;
std::optional<PrefixBytes> prefix_bytes_of(std::string_view guid);
// The RTPS participant id: bytes 8..11 of the prefix, little endian (Fast DDS 2.9,
// GuidUtils::guid_prefix_create). Meaningless under DDS Security (hashed away).
std::uint32_t participant_id_of(const PrefixBytes& prefix);
std::optional<std::uint32_t> participant_id_of(std::string_view guid);
// Whether the prefix starts with an identity's 47 bits.
bool identity_matches(const PrefixBytes& prefix, const IdentityBits& expected);
bool identity_matches(std::string_view guid, const IdentityBits& expected);

}  // namespace skein::transport
