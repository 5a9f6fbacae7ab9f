#pragma once
/// \file
/// The CANopen object dictionary entries Anguilla uses, by name: CiA 301 communication objects
/// and CiA 402 drive objects, with their sub-indices and the values with a meaning. The master
/// (master_config.cpp, cia402_master_frames.cpp), the PDO layout (pdo_mapping.h) and the
/// simulated drive (drivers/sim) all name them from here, so the two sides of the bus cannot
/// drift apart. COB-ID bases are in canopen_frames.h (namespace cob).
///
/// Example:
///   SdoTransfer::download({od::kModesOfOperation, 0}, od::kModeCyclicSynchronousPosition, 1);
///   od.get(od::kSoftwarePositionLimit, od::kPositionLimitMin);

#include <cstdint>

namespace anguilla::can::canopen::od {

// --- CiA 301 communication objects (0x1000..0x1FFF) ---------------------------------------
inline constexpr std::uint16_t kDeviceType = 0x1000;         ///< u32, ro
inline constexpr std::uint16_t kErrorRegister = 0x1001;      ///< u8, ro
inline constexpr std::uint16_t kHeartbeatConsumer = 0x1016;  ///< :01.. u32 (node << 16 | ms)
inline constexpr std::uint16_t kHeartbeatProducer = 0x1017;  ///< u16 [ms], 0 = off
inline constexpr std::uint16_t kIdentity = 0x1018;           ///< :01 vendor id
inline constexpr std::uint16_t kFirstCommunicationObject = 0x1000;
inline constexpr std::uint16_t kLastCommunicationObject = 0x1FFF;
/// PDO communication (RPDO n: 0x1400 + n - 1, TPDO n: 0x1800 + n - 1) and mapping
/// (0x1600 + n - 1, 0x1A00 + n - 1) parameters.
inline constexpr std::uint16_t kRpdo1Communication = 0x1400;
inline constexpr std::uint16_t kRpdo1Mapping = 0x1600;
inline constexpr std::uint16_t kTpdo1Communication = 0x1800;
inline constexpr std::uint16_t kTpdo2Communication = 0x1801;
inline constexpr std::uint16_t kTpdo1Mapping = 0x1A00;
inline constexpr std::uint16_t kTpdo2Mapping = 0x1A01;
/// Sub-indices of a PDO communication parameter.
inline constexpr std::uint8_t kPdoCobId = 1;
inline constexpr std::uint8_t kPdoTransmissionType = 2;
/// Sub-index 0 of a record: its number of entries (a PDO mapping: of mapped objects).
inline constexpr std::uint8_t kCount = 0;
/// The first heartbeat consumer entry of 0x1016.
inline constexpr std::uint8_t kFirstConsumer = 1;

// --- CiA 402 drive objects -----------------------------------------------------------------
inline constexpr std::uint16_t kAbortConnectionOption = 0x6007;    ///< i16 (canopen_frames.h)
inline constexpr std::uint16_t kErrorCode = 0x603F;                ///< u16, ro
inline constexpr std::uint16_t kControlword = 0x6040;              ///< u16
inline constexpr std::uint16_t kStatusword = 0x6041;               ///< u16, ro
inline constexpr std::uint16_t kModesOfOperation = 0x6060;         ///< i8
inline constexpr std::uint16_t kModesOfOperationDisplay = 0x6061;  ///< i8, ro
inline constexpr std::uint16_t kPositionActual = 0x6064;           ///< i32 [counts], ro
inline constexpr std::uint16_t kFollowingErrorWindow = 0x6065;     ///< u32 [counts]
inline constexpr std::uint16_t kVelocityActual = 0x606C;           ///< i32 [counts/s], ro
inline constexpr std::uint16_t kTargetPosition = 0x607A;           ///< i32 [counts]
inline constexpr std::uint16_t kSoftwarePositionLimit = 0x607D;    ///< :01 min, :02 max
inline constexpr std::uint16_t kInterpolationTimePeriod = 0x60C2;  ///< :01 mantissa, :02 exp.
inline constexpr std::uint8_t kPositionLimitMin = 1;
inline constexpr std::uint8_t kPositionLimitMax = 2;
inline constexpr std::uint8_t kInterpolationMantissa = 1;
inline constexpr std::uint8_t kInterpolationExponent = 2;

/// 0x6060 / 0x6061: cyclic synchronous position mode, the only one the master uses.
inline constexpr std::int8_t kModeCyclicSynchronousPosition = 8;
/// 0x1000: a CiA 402 servo drive (device profile 402, type 2).
inline constexpr std::uint32_t kDeviceTypeServoDrive = 0x00020192;
/// Bit 0 of the error register 0x1001: generic error.
inline constexpr std::uint8_t kGenericErrorBit = 0x01;

}  // namespace anguilla::can::canopen::od
