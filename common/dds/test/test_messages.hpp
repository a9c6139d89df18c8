#pragma once
// Sample messages with every field set, for round-trip tests.

#include "argus/msg/sensor.h"

namespace argus::dds::test {

inline msg::Image make_image(uint32_t width, uint32_t height, uint64_t seq) {
  msg::Image m;
  m.header().stamp_ns(1'700'000'000'123'456'789LL + static_cast<int64_t>(seq));
  m.header().seq(seq);
  m.header().frame_id("camera_test");
  m.width_px(width);
  m.height_px(height);
  m.encoding("bgr8");
  m.step_bytes(width * 3);
  m.data().resize(static_cast<size_t>(width) * height * 3);
  for (size_t i = 0; i < m.data().size(); ++i) {
    m.data()[i] = static_cast<uint8_t>((i * 131 + seq * 7) & 0xff);
  }
  return m;
}

}  // namespace argus::dds::test
