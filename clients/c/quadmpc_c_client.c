/* quadmpc-c-client — a quadmpc client in C on Cyclone DDS (another vendor, another
 * language than the service's Fast DDS / C++). The types come from the same idl/ .idl
 * files, compiled by Cyclone's idlc; that the two sides understand each other is the
 * point of this program (docs/clients.md uses it as the worked example).
 *
 * What it does: reads quadmpc/robot_state, quadmpc/sensor_state and
 * quadmpc/controller_status, and publishes
 * quadmpc/gait_command through a short script, printing what it sees:
 *   1. stand  (MODE_STAND)                         for --stand seconds
 *   2. trot   (MODE_LOCOMOTION, GAIT_TROT, --vx/--vy/--yaw-rate) for --trot seconds
 *   3. stop   (MODE_STAND, zero velocity)          for --stop seconds
 * Durations are in simulator time (RobotState.stamp), so the script means the same on
 * a loaded machine and in lock-step. Commands are re-sent at 10 Hz (wall clock) and at
 * every phase change. Ctrl-C sends the stop command before leaving.
 * The last line is a summary ("summary: key=value ..."); the exit code is 0 when
 * robot states were received and the script ran to its end, 1 otherwise, 2 on bad usage.
 *
 * QoS (must be request/offered-compatible with the contract, idl/dds/topics.h):
 *   robot_state        reader: best effort, volatile, keep last 1 (matches the reliable writer)
 *   sensor_state       reader: as robot_state
 *   controller_status  reader: reliable, transient local, keep last 1
 *   gait_command       writer: reliable, transient local, keep last 1
 * All with XCDR1 data representation (types are final), which Fast DDS 2.9 speaks.
 *
 * Domain: --domain N, else $QUADMPC_DOMAIN, else 0. Profile: --profile loopback|default,
 * else $QUADMPC_PROFILE. With "loopback" and CYCLONEDDS_URI unset, Cyclone is told to use
 * 127.0.0.1 with multicast (Linux's lo lacks the MULTICAST flag, and without
 * multicast="true" Cyclone never discovers Fast DDS participants there).
 */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dds/dds.h"

#include "controller_status.h"
#include "estop.h"
#include "gait_command.h"
#include "robot_state.h"
#include "sensor_state.h"

/* The contract's topic names (idl/dds/topics.h). */
#define TOPIC_ROBOT_STATE "quadmpc/robot_state"
#define TOPIC_SENSOR_STATE "quadmpc/sensor_state"
#define TOPIC_GAIT_COMMAND "quadmpc/gait_command"
#define TOPIC_CONTROLLER_STATUS "quadmpc/controller_status"
#define TOPIC_ESTOP "quadmpc/estop"

/* CYCLONEDDS_URI used for the loopback profile when the user has not set one. */
#define LOOPBACK_URI                                              \
  "<General><Interfaces><NetworkInterface address=\"127.0.0.1\" " \
  "multicast=\"true\"/></Interfaces></General>"

enum { kMaxDomainId = 232 };

typedef struct {
  int domain;
  const char* profile;
  double stand_s; /* s of sim time */
  double trot_s;  /* s of sim time */
  double stop_s;  /* s of sim time */
  double vx, vy, yaw_rate;
  double body_height; /* m, 0 = controller default */
  double wait_s;      /* wall s: longest wait for the first / next robot state */
  double print_hz;    /* wall Hz of the status line */
  bool dump;  /* print every field of the first RobotState / SensorState / ControllerStatus */
  bool probe; /* only wait for a ControllerStatus (a health check), publish nothing */
  const char* estop; /* "engage" or "clear": publish one EStop and exit; NULL = the script */
} Options;

static volatile sig_atomic_t g_interrupted = 0;
static void OnSignal(int sig) {
  (void)sig;
  g_interrupted = 1;
}

/* ------------------------------------------------------------------ names */
static const char* ModeName(quadmpc_msg_Mode m) {
  static const char* names[] = {"PASSIVE", "STAND", "LOCOMOTION", "SIT", "DAMP"};
  return (unsigned)m < sizeof names / sizeof *names ? names[m] : "?";
}
static const char* GaitName(quadmpc_msg_Gait g) {
  static const char* names[] = {"STAND", "TROT", "WALK", "PACE", "BOUND", "PRONK", "GALLOP"};
  return (unsigned)g < sizeof names / sizeof *names ? names[g] : "?";
}
static const char* StateName(quadmpc_msg_ControllerState s) {
  static const char* names[] = {"PASSIVE",      "STANDING_UP", "STANDING", "LOCOMOTION",
                                "SITTING_DOWN", "DAMP",        "FAULT"};
  return (unsigned)s < sizeof names / sizeof *names ? names[s] : "?";
}
static const char* MpcName(quadmpc_msg_MpcStatus s) {
  static const char* names[] = {
      "NOT_RUN", "SOLVED",          "INACCURATE",       "FAILED",
      "LATE",    "INVALID_PROBLEM", "NON_FINITE_INPUT", "NON_FINITE_OUTPUT"};
  return (unsigned)s < sizeof names / sizeof *names ? names[s] : "?";
}
static const char* FaultName(quadmpc_msg_Fault f) {
  static const char* names[] = {"NONE", "STALE_STATE",      "INVALID_STATE", "FALLEN",
                                "MPC",  "COMMANDS_REFUSED", "ESTIMATOR"};
  return (unsigned)f < sizeof names / sizeof *names ? names[f] : "?";
}

/* ------------------------------------------------------------------ options */
static void Usage(FILE* out) {
  fprintf(out,
          "usage: quadmpc-c-client [OPTIONS]\n"
          "Reads quadmpc/robot_state and sensor_state, publishes quadmpc/gait_command:\n"
          "stand, trot, stop.\n"
          "  --domain N         DDS domain 0..232 (default $QUADMPC_DOMAIN or 0)\n"
          "  --profile NAME     loopback|default (default $QUADMPC_PROFILE or default);\n"
          "                     loopback sets CYCLONEDDS_URI to 127.0.0.1 + multicast if unset\n"
          "  --stand S          seconds (sim time) of MODE_STAND first (default 3)\n"
          "  --trot S           seconds of trot (default 4)\n"
          "  --stop S           seconds of MODE_STAND at the end (default 2)\n"
          "  --vx V --vy V      trot velocity, m/s, heading frame (default 0.3, 0)\n"
          "  --yaw-rate W       trot yaw rate, rad/s (default 0)\n"
          "  --body-height H    m, 0 = controller default (default 0)\n"
          "  --wait S           wall seconds to wait for robot states (default 20)\n"
          "  --print-hz F       status lines per wall second (default 2)\n"
          "  --dump             print every field of the first RobotState, SensorState and\n"
          "                     ControllerStatus\n"
          "  --probe            health check: wait (--wait s) for a ControllerStatus, print\n"
          "                     it, exit 0; exit 1 when none comes; publishes nothing\n"
          "  --estop engage|clear  publish one quadmpc/estop (engaged: the service damps at\n"
          "                     once and latches; clear: it stays damped until the next\n"
          "                     command) and exit: 0 acknowledged, 1 no reader or no ack\n"
          "  --help\n");
}

static bool ParseDouble(const char* text, double lo, double hi, double* out) {
  char* end = NULL;
  errno = 0;
  const double v = strtod(text, &end);
  if (end == text || *end != '\0' || errno != 0 || !isfinite(v) || v < lo || v > hi) return false;
  *out = v;
  return true;
}

static bool ParseDomain(const char* text, int* out) {
  char* end = NULL;
  errno = 0;
  const long v = strtol(text, &end, 10);
  if (end == text || *end != '\0' || errno != 0 || v < 0 || v > kMaxDomainId) return false;
  *out = (int)v;
  return true;
}

/* Returns 0 on success, 2 on bad usage (message printed), -1 for --help. */
static int ParseOptions(int argc, char** argv, Options* o) {
  *o = (Options){.domain = 0,
                 .profile = "default",
                 .stand_s = 3,
                 .trot_s = 4,
                 .stop_s = 2,
                 .vx = 0.3,
                 .vy = 0,
                 .yaw_rate = 0,
                 .body_height = 0,
                 .wait_s = 20,
                 .print_hz = 2,
                 .dump = false,
                 .probe = false,
                 .estop = NULL};
  const char* env_domain = getenv("QUADMPC_DOMAIN");
  if (env_domain != NULL && *env_domain && !ParseDomain(env_domain, &o->domain)) {
    fprintf(stderr, "QUADMPC_DOMAIN must be an integer in [0, %d], got '%s'\n", kMaxDomainId,
            env_domain);
    return 2;
  }
  const char* env_profile = getenv("QUADMPC_PROFILE");
  if (env_profile != NULL && *env_profile) o->profile = env_profile;

  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) return -1;
    if (strcmp(a, "--dump") == 0) {
      o->dump = true;
      continue;
    }
    if (strcmp(a, "--probe") == 0) {
      o->probe = true;
      continue;
    }
    if (i + 1 >= argc) {
      fprintf(stderr, "%s: missing value (or unknown option)\n", a);
      return 2;
    }
    const char* v = argv[++i];
    bool ok = true;
    if (strcmp(a, "--domain") == 0)
      ok = ParseDomain(v, &o->domain);
    else if (strcmp(a, "--profile") == 0)
      o->profile = v;
    else if (strcmp(a, "--stand") == 0)
      ok = ParseDouble(v, 0, 3600, &o->stand_s);
    else if (strcmp(a, "--trot") == 0)
      ok = ParseDouble(v, 0, 3600, &o->trot_s);
    else if (strcmp(a, "--stop") == 0)
      ok = ParseDouble(v, 0, 3600, &o->stop_s);
    else if (strcmp(a, "--vx") == 0)
      ok = ParseDouble(v, -5, 5, &o->vx);
    else if (strcmp(a, "--vy") == 0)
      ok = ParseDouble(v, -5, 5, &o->vy);
    else if (strcmp(a, "--yaw-rate") == 0)
      ok = ParseDouble(v, -10, 10, &o->yaw_rate);
    else if (strcmp(a, "--body-height") == 0)
      ok = ParseDouble(v, 0, 1, &o->body_height);
    else if (strcmp(a, "--wait") == 0)
      ok = ParseDouble(v, 0.1, 3600, &o->wait_s);
    else if (strcmp(a, "--print-hz") == 0)
      ok = ParseDouble(v, 0, 1000, &o->print_hz);
    else if (strcmp(a, "--estop") == 0) {
      ok = strcmp(v, "engage") == 0 || strcmp(v, "clear") == 0;
      o->estop = v;
    } else {
      fprintf(stderr, "unknown option '%s'\n", a);
      Usage(stderr);
      return 2;
    }
    if (!ok) {
      fprintf(stderr, "%s: bad value '%s'\n", a, v);
      return 2;
    }
  }
  return 0;
}

/* Cyclone has no XML profiles of Fast DDS's kind: "loopback" becomes a CYCLONEDDS_URI. */
static void ApplyProfile(const char* profile) {
  const char* uri = getenv("CYCLONEDDS_URI");
  const bool uri_set = uri != NULL && *uri;
  if (strcmp(profile, "loopback") == 0) {
    if (!uri_set) {
      setenv("CYCLONEDDS_URI", LOOPBACK_URI, 1);
      printf("profile: loopback (CYCLONEDDS_URI set to 127.0.0.1, multicast)\n");
    } else {
      printf("profile: loopback, CYCLONEDDS_URI from the environment kept\n");
    }
  } else if (strcmp(profile, "default") == 0) {
    printf("profile: default (Cyclone's own interface choice%s)\n",
           uri_set ? ", CYCLONEDDS_URI from the environment" : "");
  } else {
    printf(
        "profile: '%s' is not a name this client knows (Fast DDS XML files do not apply "
        "to Cyclone); using %s\n",
        profile, uri_set ? "CYCLONEDDS_URI" : "Cyclone's defaults");
  }
}

/* ------------------------------------------------------------------ time */
static double WallNow(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ------------------------------------------------------------------ dumps */
static void DumpArray(const char* prefix, const char* name, const double* v, int n) {
  for (int i = 0; i < n; ++i) printf("%s.%s[%d]=%.17g\n", prefix, name, i, v[i]);
}
static void DumpCounts(const char* prefix, const char* name, const uint32_t* v, int n) {
  for (int i = 0; i < n; ++i) printf("%s.%s[%d]=%" PRIu32 "\n", prefix, name, i, v[i]);
}
static void DumpBools(const char* prefix, const char* name, const bool* v, int n) {
  for (int i = 0; i < n; ++i) printf("%s.%s[%d]=%d\n", prefix, name, i, v[i] ? 1 : 0);
}

static void DumpRobotState(const quadmpc_msg_RobotState* s) {
  const char* p = "robot_state";
  printf("%s.seq=%" PRIu64 "\n%s.stamp=%.17g\n%s.sim_session=%" PRIu32 "\n", p, s->seq, p, s->stamp,
         p, s->sim_session);
  DumpArray(p, "position", s->position, 3);
  DumpArray(p, "orientation", s->orientation, 4);
  DumpArray(p, "linear_velocity", s->linear_velocity, 3);
  DumpArray(p, "angular_velocity_body", s->angular_velocity_body, 3);
  DumpArray(p, "angular_velocity_world", s->angular_velocity_world, 3);
  DumpArray(p, "q", s->q, 12);
  DumpArray(p, "qd", s->qd, 12);
  DumpArray(p, "tau", s->tau, 12);
  DumpBools(p, "foot_contact", s->foot_contact, 4);
  DumpArray(p, "foot_normal_force", s->foot_normal_force, 4);
  DumpArray(p, "imu_gyro", s->imu_gyro, 3);
  DumpArray(p, "imu_accel", s->imu_accel, 3);
  printf("%s.missed_commands=%" PRIu32 "\n%s.rejected_commands=%" PRIu32
         "\n%s.watchdog_trips=%" PRIu32 "\n",
         p, s->missed_commands, p, s->rejected_commands, p, s->watchdog_trips);
}

static void DumpSensorState(const quadmpc_msg_SensorState* s) {
  const char* p = "sensor_state";
  printf("%s.seq=%" PRIu64 "\n%s.stamp=%.17g\n%s.sim_session=%" PRIu32 "\n", p, s->seq, p, s->stamp,
         p, s->sim_session);
  DumpArray(p, "imu_orientation", s->imu_orientation, 4);
  DumpArray(p, "imu_gyro", s->imu_gyro, 3);
  DumpArray(p, "imu_accel", s->imu_accel, 3);
  DumpArray(p, "q", s->q, 12);
  DumpArray(p, "qd", s->qd, 12);
  DumpArray(p, "tau_est", s->tau_est, 12);
  DumpArray(p, "foot_force_raw", s->foot_force_raw, 4);
  printf("%s.missed_commands=%" PRIu32 "\n%s.rejected_commands=%" PRIu32
         "\n%s.watchdog_trips=%" PRIu32 "\n",
         p, s->missed_commands, p, s->rejected_commands, p, s->watchdog_trips);
}

static void DumpControllerStatus(const quadmpc_msg_ControllerStatus* s) {
  const char* p = "controller_status";
  printf("%s.seq=%" PRIu64 "\n%s.state_seq=%" PRIu64 "\n%s.stamp=%.17g\n", p, s->seq, p,
         s->state_seq, p, s->stamp);
  printf("%s.state=%d\n%s.mode=%d\n%s.gait=%d\n%s.phase=%.17g\n", p, (int)s->state, p, (int)s->mode,
         p, (int)s->gait, p, s->phase);
  DumpBools(p, "stance", s->stance, 4);
  DumpBools(p, "early_contact", s->early_contact, 4);
  DumpBools(p, "late_contact", s->late_contact, 4);
  printf(
      "%s.vx=%.17g\n%s.vy=%.17g\n%s.yaw_rate=%.17g\n%s.body_height=%.17g\n"
      "%s.step_height=%.17g\n%s.command_clamped=%d\n",
      p, s->vx, p, s->vy, p, s->yaw_rate, p, s->body_height, p, s->step_height, p,
      s->command_clamped ? 1 : 0);
  printf(
      "%s.measured_vx=%.17g\n%s.measured_vy=%.17g\n%s.measured_yaw_rate=%.17g\n"
      "%s.measured_height=%.17g\n",
      p, s->measured_vx, p, s->measured_vy, p, s->measured_yaw_rate, p, s->measured_height);
  printf("%s.mpc_status=%d\n%s.mpc_solve_time=%.17g\n%s.mpc_iterations=%" PRIu32
         "\n%s.horizon_steps=%" PRIu32 "\n%s.mpc_dt=%.17g\n%s.mpc_solves=%" PRIu64 "\n",
         p, (int)s->mpc_status, p, s->mpc_solve_time, p, s->mpc_iterations, p, s->horizon_steps, p,
         s->mpc_dt, p, s->mpc_solves);
  printf("%s.qp_status=%d\n%s.ik_failures=%" PRIu32 "\n", p, (int)s->qp_status, p, s->ik_failures);
  printf("%s.fault=%d\n%s.rejected_states=%" PRIu32 "\n%s.stale_state_events=%" PRIu32
         "\n%s.clamped_commands=%" PRIu32 "\n%s.mpc_failures=%" PRIu32 "\n%s.mpc_late=%" PRIu32
         "\n%s.early_contacts=%" PRIu32 "\n%s.late_contacts=%" PRIu32 "\n",
         p, (int)s->fault, p, s->rejected_states, p, s->stale_state_events, p, s->clamped_commands,
         p, s->mpc_failures, p, s->mpc_late, p, s->early_contacts, p, s->late_contacts);
  printf("%s.rejection=%d\n", p, (int)s->rejection);
  DumpCounts(p, "rejections", s->rejections, 14);
  printf("%s.commands_refused=%" PRIu32 "\n%s.commands_rejected=%" PRIu32 "\n", p,
         s->commands_refused, p, s->commands_rejected);
  printf("%s.estimation_source=%d\n%s.estimator_health=%d\n", p, (int)s->estimation_source, p,
         (int)s->estimator_health);
  DumpArray(p, "estimated_position", s->estimated_position, 3);
  DumpArray(p, "estimated_orientation", s->estimated_orientation, 4);
  DumpArray(p, "estimated_velocity", s->estimated_velocity, 3);
  DumpBools(p, "contact_believed", s->contact_believed, 4);
  printf("%s.innovation_position=%.17g\n%s.innovation_velocity=%.17g\n%s.estimator_resets=%" PRIu32
         "\n",
         p, s->innovation_position, p, s->innovation_velocity, p, s->estimator_resets);
  printf("%s.authority_held=%d\n%s.authority_source=%d\n%s.authority_id=%" PRIu32
         "\n%s.authority_changes=%" PRIu32 "\n%s.commands_ignored=%" PRIu32 "\n",
         p, s->authority_held ? 1 : 0, p, (int)s->authority_source, p, s->authority_id, p,
         s->authority_changes, p, s->commands_ignored);
  printf("%s.lease_expired=%d\n%s.lease_expirations=%" PRIu32
         "\n%s.estop_latched=%d\n"
         "%s.estops_engaged=%" PRIu32 "\n%s.estops_cleared=%" PRIu32 "\n",
         p, s->lease_expired ? 1 : 0, p, s->lease_expirations, p, s->estop_latched ? 1 : 0, p,
         s->estops_engaged, p, s->estops_cleared);
}

/* ------------------------------------------------------------------ DDS */
typedef struct {
  dds_entity_t participant;
  dds_entity_t state_reader;
  dds_entity_t sensor_reader;
  dds_entity_t status_reader;
  dds_entity_t command_writer;
  dds_entity_t estop_writer;
  dds_entity_t waitset;
} Dds;

static dds_qos_t* MakeQos(bool reliable, bool transient_local) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_SECS(1));
  dds_qset_durability(qos,
                      transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
  return qos;
}

static bool Check(dds_entity_t e, const char* what) {
  if (e >= 0) return true;
  fprintf(stderr, "cannot create %s: %s\n", what, dds_strretcode(e));
  return false;
}

static bool DdsOpen(int domain, Dds* d) {
  memset(d, 0, sizeof *d);
  dds_qos_t* pqos = dds_create_qos();
  dds_qset_entity_name(pqos, "quadmpc-c-client");
  d->participant = dds_create_participant((dds_domainid_t)domain, pqos, NULL);
  dds_delete_qos(pqos);
  if (!Check(d->participant, "participant")) return false;

  const dds_entity_t state_topic =
      dds_create_topic(d->participant, &quadmpc_msg_RobotState_desc, TOPIC_ROBOT_STATE, NULL, NULL);
  const dds_entity_t sensor_topic = dds_create_topic(d->participant, &quadmpc_msg_SensorState_desc,
                                                     TOPIC_SENSOR_STATE, NULL, NULL);
  const dds_entity_t status_topic = dds_create_topic(
      d->participant, &quadmpc_msg_ControllerStatus_desc, TOPIC_CONTROLLER_STATUS, NULL, NULL);
  const dds_entity_t command_topic = dds_create_topic(d->participant, &quadmpc_msg_GaitCommand_desc,
                                                      TOPIC_GAIT_COMMAND, NULL, NULL);
  const dds_entity_t estop_topic =
      dds_create_topic(d->participant, &quadmpc_msg_EStop_desc, TOPIC_ESTOP, NULL, NULL);
  if (!Check(state_topic, "topic " TOPIC_ROBOT_STATE) ||
      !Check(sensor_topic, "topic " TOPIC_SENSOR_STATE) ||
      !Check(status_topic, "topic " TOPIC_CONTROLLER_STATUS) ||
      !Check(command_topic, "topic " TOPIC_GAIT_COMMAND) ||
      !Check(estop_topic, "topic " TOPIC_ESTOP)) {
    return false;
  }

  dds_qos_t* qos = MakeQos(false, false);
  d->state_reader = dds_create_reader(d->participant, state_topic, qos, NULL);
  d->sensor_reader = dds_create_reader(d->participant, sensor_topic, qos, NULL);
  dds_delete_qos(qos);
  qos = MakeQos(true, true);
  d->status_reader = dds_create_reader(d->participant, status_topic, qos, NULL);
  d->command_writer = dds_create_writer(d->participant, command_topic, qos, NULL);
  d->estop_writer = dds_create_writer(d->participant, estop_topic, qos, NULL);
  dds_delete_qos(qos);
  if (!Check(d->state_reader, "robot_state reader") ||
      !Check(d->sensor_reader, "sensor_state reader") ||
      !Check(d->status_reader, "controller_status reader") ||
      !Check(d->command_writer, "gait_command writer") || !Check(d->estop_writer, "estop writer")) {
    return false;
  }

  d->waitset = dds_create_waitset(d->participant);
  const dds_entity_t state_cond = dds_create_readcondition(d->state_reader, DDS_ANY_STATE);
  const dds_entity_t sensor_cond = dds_create_readcondition(d->sensor_reader, DDS_ANY_STATE);
  const dds_entity_t status_cond = dds_create_readcondition(d->status_reader, DDS_ANY_STATE);
  if (!Check(d->waitset, "waitset") || !Check(state_cond, "read condition") ||
      !Check(sensor_cond, "read condition") || !Check(status_cond, "read condition")) {
    return false;
  }
  if (dds_waitset_attach(d->waitset, state_cond, 0) < 0 ||
      dds_waitset_attach(d->waitset, sensor_cond, 2) < 0 ||
      dds_waitset_attach(d->waitset, status_cond, 1) < 0) {
    fprintf(stderr, "cannot attach the read conditions to the waitset\n");
    return false;
  }
  return true;
}

/* Takes every available sample, keeping the newest valid one in *out. Returns how many. */
static int TakeAll(dds_entity_t reader, void* out) {
  int taken = 0;
  for (;;) {
    void* samples[1] = {out};
    dds_sample_info_t info;
    const dds_return_t n = dds_take(reader, samples, &info, 1, 1);
    if (n <= 0) break;
    if (info.valid_data) ++taken;
  }
  return taken;
}

static int32_t MatchedReaders(dds_entity_t writer) {
  dds_publication_matched_status_t st;
  return dds_get_publication_matched_status(writer, &st) == DDS_RETCODE_OK
             ? (int32_t)st.current_count
             : 0;
}

/* ------------------------------------------------------------------ the probe */
/* Waits for one ControllerStatus; prints it on one line. Returns the exit code. */
static int Probe(Dds* d, double wait_s) {
  quadmpc_msg_ControllerStatus s;
  memset(&s, 0, sizeof s);
  const double deadline = WallNow() + wait_s;
  while (!g_interrupted && WallNow() < deadline) {
    dds_attach_t triggered[3];
    (void)dds_waitset_wait(d->waitset, triggered, 3, DDS_MSECS(50));
    if (TakeAll(d->status_reader, &s) > 0) {
      printf("controller: %s mode=%s gait=%s fault=%s mpc=%s state_seq=%" PRIu64
             " t=%.3f height=%.3f\n",
             StateName(s.state), ModeName(s.mode), GaitName(s.gait), FaultName(s.fault),
             MpcName(s.mpc_status), s.state_seq, s.stamp, s.measured_height);
      return 0;
    }
  }
  fprintf(stderr, "quadmpc-c-client: no %s within %.1f s\n", TOPIC_CONTROLLER_STATUS, wait_s);
  return 1;
}

/* ------------------------------------------------------------------ the e-stop */
/* SendEStop: publishes one EStop (engaged or cleared) once a reader is matched, and
 * waits for its acknowledgement. The call a C program makes to stop the robot. */
static bool SendEStop(Dds* d, bool engaged, double wait_s) {
  const double deadline = WallNow() + wait_s;
  while (MatchedReaders(d->estop_writer) == 0 && WallNow() < deadline && !g_interrupted) {
    dds_sleepfor(DDS_MSECS(10));
  }
  if (MatchedReaders(d->estop_writer) == 0) {
    fprintf(stderr, "quadmpc-c-client: no %s reader within %.1f s\n", TOPIC_ESTOP, wait_s);
    return false;
  }
  quadmpc_msg_EStop e;
  memset(&e, 0, sizeof e);
  e.seq = (uint64_t)(WallNow() * 1e6);
  e.stamp = WallNow();
  snprintf(e.source, sizeof e.source, "%s", "c-client");
  e.engaged = engaged;
  const dds_return_t rc = dds_write(d->estop_writer, &e);
  if (rc != DDS_RETCODE_OK) {
    fprintf(stderr, "estop write failed: %s\n", dds_strretcode(rc));
    return false;
  }
  const bool acked = dds_wait_for_acks(d->estop_writer, DDS_SECS(2)) == DDS_RETCODE_OK;
  printf("estop: %s%s\n", engaged ? "engaged" : "cleared", acked ? "" : " (not acknowledged)");
  return acked;
}

/* ------------------------------------------------------------------ the script */
typedef enum { kPhaseWaiting, kPhaseStand, kPhaseTrot, kPhaseStop, kPhaseDone } Phase;

static const char* PhaseName(Phase p) {
  static const char* names[] = {"waiting", "stand", "trot", "stop", "done"};
  return names[p];
}

static void FillCommand(const Options* o, Phase phase, double stamp, uint64_t seq,
                        quadmpc_msg_GaitCommand* c) {
  memset(c, 0, sizeof *c);
  /* source SOURCE_OTHER (the weakest operator) and lease 0 (the service's default,
   * 0.5 s of sim time): re-sent at 10 Hz, the lease never runs out while we live. */
  c->source = quadmpc_msg_SOURCE_OTHER;
  c->lease = 0.0;
  c->seq = seq;
  c->stamp = stamp;
  c->body_height = o->body_height;
  if (phase == kPhaseTrot) {
    c->mode = quadmpc_msg_MODE_LOCOMOTION;
    c->gait = quadmpc_msg_GAIT_TROT;
    c->vx = o->vx;
    c->vy = o->vy;
    c->yaw_rate = o->yaw_rate;
  } else {
    c->mode = quadmpc_msg_MODE_STAND;
    c->gait = quadmpc_msg_GAIT_STAND;
  }
}

static bool Publish(Dds* d, const Options* o, Phase phase, double stamp, uint64_t* seq,
                    bool announce) {
  quadmpc_msg_GaitCommand c;
  FillCommand(o, phase, stamp, ++*seq, &c);
  const dds_return_t rc = dds_write(d->command_writer, &c);
  if (rc != DDS_RETCODE_OK) {
    fprintf(stderr, "gait_command write failed: %s\n", dds_strretcode(rc));
    return false;
  }
  if (announce) {
    printf("command: seq=%" PRIu64
           " phase=%s mode=%s gait=%s vx=%.3f vy=%.3f yaw_rate=%.3f "
           "t=%.3f readers=%" PRId32 "\n",
           c.seq, PhaseName(phase), ModeName(c.mode), GaitName(c.gait), c.vx, c.vy, c.yaw_rate,
           stamp, MatchedReaders(d->command_writer));
  }
  return true;
}

int main(int argc, char** argv) {
  Options o;
  const int parse = ParseOptions(argc, argv, &o);
  if (parse == -1) {
    Usage(stdout);
    return 0;
  }
  if (parse != 0) return parse;
  setvbuf(stdout, NULL, _IOLBF, 0); /* one line at a time, also into pipes */
  signal(SIGINT, OnSignal);
  signal(SIGTERM, OnSignal);

  ApplyProfile(o.profile);
  printf("domain: %d\n", o.domain);
  Dds d;
  if (!DdsOpen(o.domain, &d)) {
    if (d.participant > 0) dds_delete(d.participant);
    return 1;
  }

  if (o.estop != NULL) {
    const bool ok = SendEStop(&d, strcmp(o.estop, "engage") == 0, o.wait_s);
    dds_delete(d.participant);
    return ok ? 0 : 1;
  }
  if (o.probe) {
    const int rc = Probe(&d, o.wait_s);
    dds_delete(d.participant);
    return rc;
  }

  quadmpc_msg_RobotState state, first_state;
  quadmpc_msg_SensorState sensors;
  quadmpc_msg_ControllerStatus status;
  memset(&state, 0, sizeof state);
  memset(&first_state, 0, sizeof first_state);
  memset(&sensors, 0, sizeof sensors);
  memset(&status, 0, sizeof status);
  uint64_t states = 0, sensor_states = 0, statuses = 0, commands = 0, write_failures = 0;
  bool have_status = false;
  bool seen_state[quadmpc_msg_STATE_FAULT + 1] = {false};
  double min_height = INFINITY, max_height = -INFINITY;
  Phase phase = kPhaseWaiting;
  double phase_start = 0;             /* sim time the phase began */
  double last_state_wall = WallNow(); /* for the stale-state timeout */
  double first_state_wall = 0;
  double next_print = 0, next_resend = 0;
  const char* failure = NULL;

  printf("waiting for %s (up to %.1f s)\n", TOPIC_ROBOT_STATE, o.wait_s);
  while (phase != kPhaseDone) {
    if (g_interrupted) {
      failure = "interrupted";
      break;
    }
    dds_attach_t triggered[3];
    (void)dds_waitset_wait(d.waitset, triggered, 3, DDS_MSECS(20));
    const double now = WallNow();

    const int new_sensor_states = TakeAll(d.sensor_reader, &sensors);
    if (new_sensor_states > 0) {
      if (sensor_states == 0) {
        printf("first sensor state: seq=%" PRIu64 " t=%.3f\n", sensors.seq, sensors.stamp);
        if (o.dump) DumpSensorState(&sensors);
      }
      sensor_states += (uint64_t)new_sensor_states;
    }

    const int new_states = TakeAll(d.state_reader, &state);
    if (new_states > 0) {
      if (states == 0) {
        first_state = state;
        printf("first state: seq=%" PRIu64 " t=%.3f session=%" PRIu32 "\n", state.seq, state.stamp,
               state.sim_session);
        if (o.dump) DumpRobotState(&state);
        first_state_wall = now;
      }
      states += (uint64_t)new_states;
      last_state_wall = now;
      if (state.position[2] < min_height) min_height = state.position[2];
      if (state.position[2] > max_height) max_height = state.position[2];
    }
    const quadmpc_msg_ControllerState previous_state = status.state;
    if (TakeAll(d.status_reader, &status) > 0) {
      if (!have_status && o.dump) DumpControllerStatus(&status);
      const bool known = (unsigned)status.state <= quadmpc_msg_STATE_FAULT;
      if (!have_status || status.state != previous_state) {
        printf("controller: %s (mode %s, gait %s, fault %s)\n", StateName(status.state),
               ModeName(status.mode), GaitName(status.gait), FaultName(status.fault));
      }
      if (known) seen_state[status.state] = true;
      have_status = true;
      ++statuses;
    }

    if (now - last_state_wall > o.wait_s) {
      failure = states == 0 ? "no robot state received" : "robot state stream stopped";
      break;
    }
    if (states == 0) continue;

    /* Advance the script on simulator time. */
    const Phase before = phase;
    const double t = state.stamp;
    if (phase == kPhaseWaiting) {
      /* Start once a reader of the commands is there (else the first ones are lost to
       * discovery; transient local would still deliver the newest). */
      if (MatchedReaders(d.command_writer) > 0 || now - first_state_wall > 2.0) {
        phase = kPhaseStand;
        phase_start = t;
      }
    }
    if (phase == kPhaseStand && t - phase_start >= o.stand_s) {
      phase = kPhaseTrot;
      phase_start = t;
    }
    if (phase == kPhaseTrot && t - phase_start >= o.trot_s) {
      phase = kPhaseStop;
      phase_start = t;
    }
    if (phase == kPhaseStop && t - phase_start >= o.stop_s) { phase = kPhaseDone; }
    if (phase == kPhaseDone) break;
    if (phase == kPhaseWaiting) continue;

    if (phase != before || now >= next_resend) {
      if (Publish(&d, &o, phase, t, &commands, phase != before)) {
        next_resend = now + 0.1;
      } else {
        ++write_failures;
      }
    }
    if (o.print_hz > 0 && now >= next_print) {
      next_print = now + 1.0 / o.print_hz;
      printf("state: seq=%" PRIu64
             " t=%.3f pos=(%.3f %.3f %.3f) vel=(%.2f %.2f %.2f) "
             "contact=%d%d%d%d",
             state.seq, state.stamp, state.position[0], state.position[1], state.position[2],
             state.linear_velocity[0], state.linear_velocity[1], state.linear_velocity[2],
             state.foot_contact[0], state.foot_contact[1], state.foot_contact[2],
             state.foot_contact[3]);
      if (have_status) {
        printf(" | controller=%s mpc=%s", StateName(status.state), MpcName(status.mpc_status));
      }
      printf(" | phase=%s\n", PhaseName(phase));
    }
  }

  /* Leave the robot standing: the stop command also goes out on Ctrl-C or a stall. */
  if (commands > 0 && !Publish(&d, &o, kPhaseStop, state.stamp, &commands, true)) {
    ++write_failures;
  }
  /* Give reliable delivery of the last command a moment before the writer goes away. */
  if (commands > 0) { (void)dds_wait_for_acks(d.command_writer, DDS_SECS(1)); }

  printf("summary: states=%" PRIu64 " sensor_states=%" PRIu64 " commands=%" PRIu64
         " write_failures=%" PRIu64 " statuses=%" PRIu64,
         states, sensor_states, commands, write_failures, statuses);
  if (states > 0) {
    printf(" first_seq=%" PRIu64 " last_seq=%" PRIu64
           " t0=%.3f t1=%.3f"
           " x0=%.4f y0=%.4f z0=%.4f x1=%.4f y1=%.4f z1=%.4f min_z=%.4f max_z=%.4f",
           first_state.seq, state.seq, first_state.stamp, state.stamp, first_state.position[0],
           first_state.position[1], first_state.position[2], state.position[0], state.position[1],
           state.position[2], min_height, max_height);
  }
  printf(" controller_states=");
  bool any = false;
  for (int s = 0; s <= quadmpc_msg_STATE_FAULT; ++s) {
    if (seen_state[s]) {
      printf("%s%s", any ? "," : "", StateName((quadmpc_msg_ControllerState)s));
      any = true;
    }
  }
  printf("%s result=%s\n", any ? "" : "none", failure ? "failed" : "ok");
  if (failure) fprintf(stderr, "quadmpc-c-client: %s\n", failure);

  dds_delete(d.participant);
  return failure ? 1 : 0;
}
