// Gait patterns: which legs are on the ground when, over one gait cycle.
//
// A pattern is a period T (s), a stance fraction (duty factor) d and, per leg, a phase
// offset o_i in [0, 1). With the global gait phase φ in [0, 1), leg i's phase is
// ψ_i = frac(φ + o_i); the leg is nominally in stance while ψ_i < d (it touches down at
// ψ_i = 0 and lifts off at ψ_i = d) and in swing while ψ_i >= d.
// Legs are in the project's order FR, FL, RR, RL (0..3).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace quadmpc::gait {

inline constexpr int kNumLegs = 4;

/// The gaits the scheduler knows. Offsets are fixed per gait; the period and the duty
/// factor come from the settings (the duty factor has a default per gait, below).
enum class GaitType : std::uint8_t {
  kStand,   ///< All four feet on the ground (duty 1).
  kTrot,    ///< Diagonal pairs FR+RL, FL+RR alternate; duty 0.5.
  kWalk,    ///< Lateral-sequence four-beat walk RL, FL, RR, FR; duty 0.75.
  kPace,    ///< Lateral pairs FR+RR, FL+RL alternate; duty 0.5.
  kBound,   ///< Front pair, then rear pair; duty 0.5.
  kPronk,   ///< All four together with a flight phase; duty 0.7.
  kGallop,  ///< Rotary gallop RR, RL, FL, FR; duty 0.6.
};

inline constexpr int kNumGaitTypes = 7;

/// Lower-case name ("stand", "trot", ...).
std::string_view ToString(GaitType type);

/// Parses a lower-case name; false (and *type untouched) when unknown.
bool ParseGaitType(std::string_view name, GaitType* type);

/// One gait cycle's timing.
struct GaitPattern {
  GaitType type = GaitType::kStand;
  double period = 0.5;                              ///< Cycle duration T, s, > 0.
  double duty = 1.0;                                ///< Stance fraction d, in (0, 1].
  std::array<double, kNumLegs> offset{0, 0, 0, 0};  ///< Phase offset o_i per leg, [0, 1).

  double stance_duration() const { return duty * period; }
  double swing_duration() const { return (1.0 - duty) * period; }
};

/// The pattern of `type` with period `period` (s). Offsets and duty factors:
///   stand  d=1    o=(0, 0, 0, 0)
///   trot   d=0.5  o=(0, 0.5, 0.5, 0)
///   walk   d=0.75 o=(0.25, 0.75, 0.5, 0)      touchdowns at φ: RL 0, FL ¼, RR ½, FR ¾
///   pace   d=0.5  o=(0, 0.5, 0, 0.5)
///   bound  d=0.5  o=(0, 0, 0.5, 0.5)
///   pronk  d=0.7  o=(0, 0, 0, 0)              flight 0.3·T
///   gallop d=0.6  o=(0.4, 0.5, 0, 0.9)        rotary: touchdowns RR 0, RL 0.1, FL 0.5, FR 0.6
/// (leg i touches down at φ = frac(1 − o_i)).
GaitPattern MakeGaitPattern(GaitType type, double period);

/// The same with duty factor `duty` (in (0, 1]; the stand gait keeps 1): the offsets stay,
/// so every leg still touches down at the same phase and stays down d·T.
GaitPattern MakeGaitPattern(GaitType type, double period, double duty);

/// The duty factor MakeGaitPattern(type, period) gives each gait (the table above),
/// indexed by GaitType. A constant, not a function: as a default member initializer a call
/// made GCC 12 warn (-Wmaybe-uninitialized, a false positive) about the settings' strings.
inline constexpr std::array<double, kNumGaitTypes> kDefaultDuty = {1.0, 0.5, 0.75, 0.5,
                                                                   0.5, 0.7, 0.6};

/// Leg i's phase ψ_i = frac(φ + o_i) for global phase φ.
double LegPhase(const GaitPattern& pattern, int leg, double global_phase);

/// True when leg i is nominally in stance at global phase φ.
bool NominalStance(const GaitPattern& pattern, int leg, double global_phase);

}  // namespace quadmpc::gait
