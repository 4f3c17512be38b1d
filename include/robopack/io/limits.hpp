#pragma once
/// @file
/// The plausible bounds every reader checks after unit conversion (docs/validation.md). A
/// value outside them is refused with an error naming the file and the JSON path; they keep
/// nonsense (a mass of 5e-324 g, a 1e308 m box, 900k items) out of the planners.

#include <cstddef>

namespace robopack::io::limits {

inline constexpr double kMinContainerSide = 0.01;  ///< A container's inner side: 1 cm ..
inline constexpr double kMaxContainerSide = 20.0;  ///< .. 20 m.
inline constexpr double kMaxWallThickness = 0.2;   ///< A container wall: > 0 .. 20 cm.
inline constexpr double kMinItemSide = 0.001;      ///< An item side: 1 mm .. (the container's).
inline constexpr double kMinMass = 1e-4;           ///< An item's mass: 0.1 g ..
inline constexpr double kMaxMass = 2000.0;         ///< .. 2 t.
inline constexpr double kMaxPayload = 20000.0;     ///< container.max_payload: 0 (no limit) .. 20 t.
inline constexpr double kMaxRuleMargin = 1.0;      ///< A rule's margin: 0 .. 1 m.
inline constexpr double kMaxPenalty = 1e6;         ///< A rule's penalty: 0 .. 1e6.
inline constexpr std::size_t kMaxItems = 2000;     ///< Items of an order, quantities expanded.
inline constexpr std::size_t kMaxRules = 200;      ///< Rules of an order.
inline constexpr std::size_t kMaxListEntries = 64; ///< A type or orientation list.
inline constexpr std::size_t kMaxIdLength = 256;   ///< An item or rule id [characters].
inline constexpr std::size_t kMaxTextLength = 4096; ///< A name, description or message [characters].
inline constexpr double kMaxCoordinate = 100.0;    ///< A plan's position, a cell's xyz: |x| <= 100 m.
inline constexpr std::size_t kMaxObstacles = 1000; ///< Obstacles of a cell.
inline constexpr std::size_t kMaxJoints = 64;      ///< Joints of a cell's home, of a trajectory sample.
inline constexpr std::size_t kMaxSamples = 1000000; ///< Samples of one item's trajectory.
inline constexpr std::size_t kMaxBatchLines = 100000; ///< Orders of one batch file.
inline constexpr std::size_t kMaxFileBytes = 512u << 20; ///< Any input file: 512 MiB.

}  // namespace robopack::io::limits
