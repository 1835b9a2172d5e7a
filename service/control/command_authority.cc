#include "service/control/command_authority.h"

#include <algorithm>

namespace quadmpc::control {

std::string_view ToString(SourceKind kind) {
  switch (kind) {
    case SourceKind::kOther:
      return "other";
    case SourceKind::kMission:
      return "mission";
    case SourceKind::kTeleop:
      return "teleop";
  }
  return "unknown";
}

double CommandAuthority::LeaseOf(double requested) const {
  if (!(requested > 0.0)) return settings_.default_lease_s;
  return std::min(requested, settings_.max_lease_s);
}

CommandAuthority::Verdict CommandAuthority::Offer(std::uint64_t writer, SourceKind kind,
                                                  double lease_s, double now) {
  if (held_ && now < heard_) heard_ = now;  // time went back (a new sim session)
  const bool lapsed = held_ && now > heard_ + lease_;
  if (held_ && writer == owner_ && !lapsed) {
    heard_ = now;
    lease_ = LeaseOf(lease_s);
    kind_ = kind;
    return Verdict::kAccepted;
  }
  const bool free = !held_ || lapsed || owner_left_;
  if (!free && kind <= kind_) {
    ++ignored_;
    return Verdict::kIgnored;
  }
  if (had_owner_ && writer != owner_) ++changes_;  // also after a lapse or a clean exit
  had_owner_ = true;
  held_ = true;
  owner_left_ = false;
  owner_ = writer;
  kind_ = kind;
  heard_ = now;
  lease_ = LeaseOf(lease_s);
  return Verdict::kTookOver;
}

void CommandAuthority::WriterLeft(std::uint64_t writer) {
  if (held_ && writer == owner_) owner_left_ = true;
}

bool CommandAuthority::CheckLapsed(double now) {
  if (!held_) return false;
  if (now < heard_) heard_ = now;
  if (now <= heard_ + lease_) return false;
  held_ = false;
  ++lapses_;
  return true;
}

}  // namespace quadmpc::control
