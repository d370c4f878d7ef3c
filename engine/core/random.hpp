#pragma once
// Random numbers that are the same on every platform: the raw 64-bit Mersenne twister
// output turned into doubles by hand (the standard distributions are not specified
// bit for bit).
#include <random>

namespace talus {

// 53 random bits as a double in [0, 1).
inline double uniform01(std::mt19937_64& g) { return double(g() >> 11) * 0x1.0p-53; }

}  // namespace talus
