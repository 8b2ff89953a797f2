#include "marssim/comm/fixed_layout.hpp"

#include <cstring>
#include <limits>

#include "marssim/comm/message_sink.hpp"

namespace marssim::comm {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t kLaserHeader = 9;

double Seconds(core::Time t) { return core::ToSeconds(t); }

std::vector<double> LaserRecord(const LaserScan& m, const std::optional<TurretSync>& sync) {
  std::vector<double> v = {Seconds(m.stamp), Seconds(m.scan_period), double(m.steps_per_revolution), double(m.front_step),
                           double(m.first_step), double(m.size()),
                           sync ? Seconds(sync->stamp) : kNaN, sync ? sync->angle_rad : kNaN, sync ? sync->rate_radps : kNaN};
  v.resize(kLaserHeader + kFixedLaserBeams, kNaN);
  for (std::size_t k = 0; k < m.size() && k < kFixedLaserBeams; ++k) {
    if (m.status[k] == BeamStatus::kOk) v[kLaserHeader + k] = m.range_m[k];
    if (m.status[k] == BeamStatus::kTooNear) v[kLaserHeader + k] = -1.0;
  }
  return v;
}

}  // namespace

std::size_t FixedRecordDoubles(std::uint16_t source) {
  switch (source) {
    case kImuSource: return 7;
    case kBarometerSource: return 2;
    case kWheelEncoderSource: return 5;
    default: return source >= kFirstLaserSource ? kLaserHeader + kFixedLaserBeams : 0;
  }
}

std::optional<std::vector<std::uint8_t>> FixedRecordEncoder::Encode(const Message& message) {
  if (const auto* m = std::get_if<ImuSample>(&message)) {
    return Bytes({Seconds(m->stamp), m->gyro_radps.x(), m->gyro_radps.y(), m->gyro_radps.z(), m->accel_mps2.x(),
                  m->accel_mps2.y(), m->accel_mps2.z()});
  }
  if (const auto* m = std::get_if<BaroSample>(&message)) return Bytes({Seconds(m->stamp), m->pressure_pa});
  if (const auto* m = std::get_if<WheelEncoderSample>(&message)) {
    return Bytes({Seconds(m->stamp), double(m->counts[0]), double(m->counts[1]), double(m->counts[2]), double(m->counts[3])});
  }
  if (const auto* m = std::get_if<TurretSync>(&message)) sync_ = *m;
  if (const auto* m = std::get_if<LaserScan>(&message)) return Bytes(LaserRecord(*m, sync_));
  return std::nullopt;
}

std::vector<std::uint8_t> FixedRecordEncoder::Bytes(const std::vector<double>& values) const {
  std::vector<std::uint8_t> out(values.size() * 8);
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::uint64_t bits;
    std::memcpy(&bits, &values[i], 8);
    for (int b = 0; b < 8; ++b) {
      const int shift = order_ == ByteOrder::kLittle ? 8 * b : 8 * (7 - b);
      out[8 * i + static_cast<std::size_t>(b)] = static_cast<std::uint8_t>(bits >> shift);
    }
  }
  return out;
}

}  // namespace marssim::comm
