#pragma once
// FNV-1a, 64 bits: a digest of text that is the same on every run and machine (unlike
// std::hash), for names of cache folders and case directories.
#include <cstdint>
#include <string_view>

namespace shearbox
{
inline std::uint64_t fnv1a(std::string_view text)
{
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : text)
  {
    h ^= ch;
    h *= 1099511628211ull;
  }
  return h;
}
} // namespace shearbox
