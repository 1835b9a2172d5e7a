/* unitree_lowcmd_check — reads rt/lowcmd on Cyclone DDS the way a Go2's own software does,
 * and checks every LowCmd_ the bridge sends as unitree_sdk2 builds and checks them. It is
 * written in C against the type that Cyclone's idlc makes from idl/unitree/LowCmd_.idl, and
 * shares no code with the bridge (robot/unitree_low_cmd.*).
 *
 * What unitree_sdk2 does (unitreerobotics/unitree_sdk2, commit 21d0a3b): the command is
 * the Cyclone-generated class unitree_go::msg::dds_::LowCmd_ (include/unitree/idl/go2/
 * LowCmd_.hpp), and its crc is crc32_core((uint32_t*)&low_cmd, (sizeof(LowCmd_) >> 2) - 1)
 * (example/go2/go2_stand_example.cpp): the sample as it lies in memory, every 32-bit word
 * before the crc word. The CRC: polynomial 0x04C11DB7, register 0xFFFFFFFF, each word fed
 * most significant bit first, no reflection, no final xor. The same example sets head
 * 0xFE 0xEF, level_flag 0xFF, and sends q = PosStopF (2.146e9) where a motor has no
 * position loop (kp 0).
 *
 * Checks:
 *   layout  the idlc C struct has the member offsets and the size (812 bytes) of
 *           unitree_sdk2's class on 64-bit Linux, so a CRC over its memory is theirs
 *   per sample: crc, head, level_flag; motors 0..11 mode 0x00 (off) or 0x01 (servo) with
 *           finite values, non-negative gains and q = PosStopF where kp = 0; motors 12..19
 *           off and zero
 *   self-test: the first sample with one bit of motor 3's tau flipped must fail the CRC
 *
 *   unitree_lowcmd_check [--domain N] [--samples N] [--commanded N] [--timeout S]
 * Runs until SIGINT/SIGTERM or --timeout wall seconds. Prints one summary line
 * ("summary: received=... crc_ok=... crc_bad=... ..."). Exit 0: the layout holds, at least
 * --samples samples (default 500) were received, every one passed, at least --commanded of
 * them (default 50) commanded a motor (kp > 0), and the self-test caught the flip;
 * 1 otherwise; 2 on bad usage.
 * Profile: CYCLONEDDS_URI if set, else 127.0.0.1 with multicast (as the loopback profile).
 */
#include <math.h>
#include <signal.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "LowCmd_.h"
#include "dds/dds.h"

#define TOPIC_LOWCMD "rt/lowcmd"
#define LOOPBACK_URI                                              \
  "<General><Interfaces><NetworkInterface address=\"127.0.0.1\" " \
  "multicast=\"true\"/></Interfaces></General>"

typedef unitree_go_msg_dds__LowCmd_ LowCmd;
typedef unitree_go_msg_dds__MotorCmd_ MotorCmd;

enum { kLegMotors = 12, kMotors = 20 };
static const float kPosStopF = 2.146e9f;

typedef struct {
  long received, crc_ok, crc_bad, header_bad, motor_bad, idle_bad, commanded;
  bool self_test_done, self_test_caught;
} Counts;

static volatile sig_atomic_t g_stop = 0;
static void OnSignal(int sig) {
  (void)sig;
  g_stop = 1;
}

static double WallNow(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CRC over `words` 32-bit words of `p` (see the header). */
static uint32_t UnitreeCrc(const uint32_t* p, size_t words) {
  uint32_t crc = 0xFFFFFFFFu;
  for (size_t i = 0; i < words; ++i) {
    crc ^= p[i];
    for (int bit = 0; bit < 32; ++bit) {
      crc = (crc & 0x80000000u) ? (crc << 1) ^ 0x04C11DB7u : crc << 1;
    }
  }
  return crc;
}

static uint32_t CrcOf(const LowCmd* c) {
  return UnitreeCrc((const uint32_t*)(const void*)c, (sizeof(LowCmd) >> 2) - 1);
}

/* One expected offset; prints a line when it differs. */
static bool Offset(const char* name, size_t got, size_t want) {
  if (got == want) return true;
  printf("layout: %s at %zu, unitree_sdk2 has it at %zu\n", name, got, want);
  return false;
}

/* The naturally aligned layout of unitree_sdk2's LowCmd_ / MotorCmd_ / BmsCmd_ classes. */
static bool LayoutIsUnitrees(void) {
  bool ok = Offset("sizeof(LowCmd_)", sizeof(LowCmd), 812);
  ok &= Offset("sizeof(MotorCmd_)", sizeof(MotorCmd), 36);
  ok &= Offset("level_flag", offsetof(LowCmd, level_flag), 2);
  ok &= Offset("frame_reserve", offsetof(LowCmd, frame_reserve), 3);
  ok &= Offset("sn", offsetof(LowCmd, sn), 4);
  ok &= Offset("version", offsetof(LowCmd, version), 12);
  ok &= Offset("bandwidth", offsetof(LowCmd, bandwidth), 20);
  ok &= Offset("motor_cmd", offsetof(LowCmd, motor_cmd), 24);
  ok &= Offset("motor_cmd.q", offsetof(MotorCmd, q), 4);
  ok &= Offset("motor_cmd.kd", offsetof(MotorCmd, kd), 20);
  ok &= Offset("motor_cmd.reserve", offsetof(MotorCmd, reserve), 24);
  ok &= Offset("bms_cmd", offsetof(LowCmd, bms_cmd), 744);
  ok &= Offset("wireless_remote", offsetof(LowCmd, wireless_remote), 748);
  ok &= Offset("led", offsetof(LowCmd, led), 788);
  ok &= Offset("fan", offsetof(LowCmd, fan), 800);
  ok &= Offset("gpio", offsetof(LowCmd, gpio), 802);
  ok &= Offset("reserve", offsetof(LowCmd, reserve), 804);
  ok &= Offset("crc", offsetof(LowCmd, crc), 808);
  printf("layout: LowCmd_ %zu bytes, crc at %zu, CRC over %zu words: %s\n", sizeof(LowCmd),
         offsetof(LowCmd, crc), (sizeof(LowCmd) >> 2) - 1, ok ? "as unitree_sdk2" : "DIFFERS");
  return ok;
}

static bool LegMotorOk(const MotorCmd* m) {
  if (m->mode != 0x00 && m->mode != 0x01) return false;
  if (!isfinite(m->dq) || !isfinite(m->tau) || !isfinite(m->kp) || !isfinite(m->kd)) return false;
  if (m->kp < 0.0f || m->kd < 0.0f) return false;
  if (m->kp == 0.0f) return m->mode == 0x00 ? m->q == 0.0f || m->q == kPosStopF : m->q == kPosStopF;
  return isfinite(m->q) && fabsf(m->q) < 10.0f;
}

static bool IdleMotor(const MotorCmd* m) {
  return m->mode == 0 && m->q == 0.0f && m->dq == 0.0f && m->tau == 0.0f && m->kp == 0.0f &&
         m->kd == 0.0f;
}

static void SelfTest(const LowCmd* c, Counts* n) {
  LowCmd flipped = *c;
  uint32_t bits;
  memcpy(&bits, &flipped.motor_cmd[3].tau, sizeof bits);
  bits ^= 1u << 7;
  memcpy(&flipped.motor_cmd[3].tau, &bits, sizeof bits);
  n->self_test_done = true;
  n->self_test_caught = CrcOf(&flipped) != flipped.crc;
}

static void CheckSample(const LowCmd* c, Counts* n) {
  ++n->received;
  if (CrcOf(c) == c->crc) {
    ++n->crc_ok;
  } else if (++n->crc_bad <= 3) {
    printf("sample %ld: crc 0x%08x, computed 0x%08x\n", n->received, c->crc, CrcOf(c));
  }
  if (c->head[0] != 0xFE || c->head[1] != 0xEF || c->level_flag != 0xFF) ++n->header_bad;
  bool motors = true, commanded = false;
  for (int i = 0; i < kLegMotors; ++i) {
    motors &= LegMotorOk(&c->motor_cmd[i]);
    commanded |= c->motor_cmd[i].kp > 0.0f;
  }
  bool idle = true;
  for (int i = kLegMotors; i < kMotors; ++i) idle &= IdleMotor(&c->motor_cmd[i]);
  n->motor_bad += !motors;
  n->idle_bad += !idle;
  n->commanded += commanded;
  if (!n->self_test_done) SelfTest(c, n);
}

typedef struct {
  int domain;
  long samples, commanded;
  double timeout_s;
} Options;

static bool ParseOptions(int argc, char** argv, Options* o) {
  o->domain = 0;
  o->samples = 500;
  o->commanded = 50;
  o->timeout_s = 120.0;
  for (int i = 1; i < argc; ++i) {
    const char* value = i + 1 < argc ? argv[i + 1] : NULL;
    if (value == NULL) return false;
    if (strcmp(argv[i], "--domain") == 0) {
      o->domain = atoi(value);
    } else if (strcmp(argv[i], "--samples") == 0) {
      o->samples = atol(value);
    } else if (strcmp(argv[i], "--commanded") == 0) {
      o->commanded = atol(value);
    } else if (strcmp(argv[i], "--timeout") == 0) {
      o->timeout_s = atof(value);
    } else {
      return false;
    }
    ++i;
  }
  return o->domain >= 0 && o->domain <= 232 && o->samples > 0 && o->timeout_s > 0.0;
}

/* A best-effort, keep-last reader of rt/lowcmd (XCDR1: final types, as the robots use). */
static dds_entity_t OpenReader(int domain, dds_entity_t* participant) {
  if (getenv("CYCLONEDDS_URI") == NULL) setenv("CYCLONEDDS_URI", LOOPBACK_URI, 1);
  *participant = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
  if (*participant < 0) return *participant;
  const dds_entity_t topic =
      dds_create_topic(*participant, &unitree_go_msg_dds__LowCmd__desc, TOPIC_LOWCMD, NULL, NULL);
  if (topic < 0) return topic;
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 16);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
  const dds_entity_t reader = dds_create_reader(*participant, topic, qos, NULL);
  dds_delete_qos(qos);
  return reader;
}

/* Takes and checks samples until stopped or timed out. */
static void Run(dds_entity_t participant, dds_entity_t reader, double timeout_s, Counts* n) {
  const dds_entity_t waitset = dds_create_waitset(participant);
  (void)dds_waitset_attach(waitset, dds_create_readcondition(reader, DDS_ANY_STATE), 0);
  const double deadline = WallNow() + timeout_s;
  static LowCmd sample; /* padding stays zero: only the members are written */
  while (!g_stop && WallNow() < deadline) {
    dds_attach_t triggered;
    (void)dds_waitset_wait(waitset, &triggered, 1, DDS_MSECS(100));
    for (;;) {
      memset(&sample, 0, sizeof sample);
      void* samples[1] = {&sample};
      dds_sample_info_t info;
      if (dds_take(reader, samples, &info, 1, 1) <= 0) break;
      if (info.valid_data) CheckSample(&sample, n);
    }
  }
}

int main(int argc, char** argv) {
  Options o;
  if (!ParseOptions(argc, argv, &o)) {
    fprintf(stderr,
            "usage: unitree_lowcmd_check [--domain N] [--samples N] [--commanded N] "
            "[--timeout S]\n");
    return 2;
  }
  signal(SIGINT, OnSignal);
  signal(SIGTERM, OnSignal);
  const bool layout = LayoutIsUnitrees();
  dds_entity_t participant = 0;
  const dds_entity_t reader = OpenReader(o.domain, &participant);
  if (reader < 0) {
    fprintf(stderr, "unitree_lowcmd_check: cannot read %s: %s\n", TOPIC_LOWCMD,
            dds_strretcode(reader));
    return 1;
  }
  printf("reading %s on domain %d (Cyclone DDS)\n", TOPIC_LOWCMD, o.domain);
  fflush(stdout);
  Counts n;
  memset(&n, 0, sizeof n);
  Run(participant, reader, o.timeout_s, &n);
  dds_delete(participant);
  const bool passed = layout && n.received >= o.samples && n.crc_bad == 0 && n.header_bad == 0 &&
                      n.motor_bad == 0 && n.idle_bad == 0 && n.commanded >= o.commanded &&
                      n.self_test_caught;
  printf(
      "summary: received=%ld crc_ok=%ld crc_bad=%ld header_bad=%ld motor_bad=%ld idle_bad=%ld "
      "commanded=%ld self_test=%s layout=%s result=%s\n",
      n.received, n.crc_ok, n.crc_bad, n.header_bad, n.motor_bad, n.idle_bad, n.commanded,
      n.self_test_done ? (n.self_test_caught ? "caught" : "MISSED") : "not_run",
      layout ? "ok" : "differs", passed ? "pass" : "FAIL");
  return passed ? 0 : 1;
}
