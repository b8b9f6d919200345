// The DDS domain id of every test that opens a participant. Shared memory is
// shared across network namespaces, so tests that ctest runs in parallel
// must not share a domain: each gets its own number here.
#pragma once

namespace granflow::test::dds_domain {

inline constexpr int transport_frames = 101;
inline constexpr int transport_profiles = 102;

}  // namespace granflow::test::dds_domain
