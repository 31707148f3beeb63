// The instruction-set level (common/simd.hpp): FLEETFORM_SIMD's values, validated.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "fleetform/common/simd.hpp"

namespace fleetform {
namespace {

std::string error_of(const char* text) {
  try {
    parse_simd_level(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SimdLevel, UnsetMeansTheWidestLevelTheCpuHas) {
  const std::vector<SimdLevel> levels = supported_simd_levels();
  ASSERT_GE(levels.size(), 2u);
  EXPECT_EQ(levels.front(), SimdLevel::scalar);
  EXPECT_EQ(levels[1], SimdLevel::sse2);
  EXPECT_EQ(parse_simd_level(nullptr), levels.back());
  EXPECT_EQ(widest_simd_level(), levels.back());
}

TEST(SimdLevel, EveryLevelTheCpuHasCanBeForced) {
  for (const SimdLevel level : supported_simd_levels()) {
    EXPECT_EQ(parse_simd_level(std::string(to_string(level)).c_str()), level);
  }
}

TEST(SimdLevel, AnUnknownValueIsRefusedNamingTheVariableAndTheChoices) {
  const std::string e = error_of("avx3");
  EXPECT_NE(e.find("FLEETFORM_SIMD"), std::string::npos) << e;
  EXPECT_NE(e.find("'avx3'"), std::string::npos) << e;
  EXPECT_NE(e.find("'scalar', 'sse2', 'avx2' or 'avx512'"), std::string::npos) << e;
  EXPECT_NE(error_of(""), "");
  EXPECT_NE(error_of("AVX2"), "");  // spelled as listed, lower case
}

TEST(SimdLevel, ALevelTheCpuLacksIsRefused) {
  for (const SimdLevel level : {SimdLevel::avx2, SimdLevel::avx512}) {
    const std::string e = error_of(std::string(to_string(level)).c_str());
    if (simd_supported(level)) {
      EXPECT_EQ(e, "");
    } else {
      EXPECT_NE(e.find("this CPU lacks"), std::string::npos) << e;
    }
  }
}

}  // namespace
}  // namespace fleetform
